#pragma once
// The USGS flume's bed centre line (flume.h): angle and position of the along-bed distance s,
// exact per part (31 degree chute, catenary transition, 2.4 degree pad), and its inverse. Header
// only and free of GDAL, so that the measurement runner, built without libterrain on the GPU
// machine, reads a flume run in the same frame the generator drew it in.
#include <algorithm>
#include <cmath>

namespace sekiryu::terrain {

struct FlumeProfile {
  double s_top = 0, ts = 0, te = 0, s_end = 0;
  double a = 0, b = 0;  // transition: tan(theta) = a + b (s - ts)
  double tan_pad = 0;

  // The facility's defaults (FlumeOptions): 95 m of channel at 31 degrees to the mouth at
  // s = 82.5 m, the transition from 74 m, a 2.4 degree pad 40 m long.
  static FlumeProfile make(double length = 95, double slope_deg = 31, double pad_slope_deg = 2.4, double transition_start = 74,
                           double transition_end = 82.5, double pad_length = 40) {
    constexpr double pi = 3.14159265358979323846;
    FlumeProfile p;
    p.s_top = transition_end - length;
    p.ts = transition_start;
    p.te = transition_end;
    p.s_end = transition_end + pad_length;
    p.a = std::tan(slope_deg * pi / 180);
    p.tan_pad = std::tan(pad_slope_deg * pi / 180);
    p.b = (p.tan_pad - p.a) / (p.te - p.ts);
    return p;
  }
  double theta(double s) const {
    if (s <= ts) return std::atan(a);
    if (s >= te) return std::atan(tan_pad);
    return std::atan(a + b * (s - ts));
  }
  // x = int cos(theta) ds, z = -int sin(theta) ds; with tan(theta) = q linear in s these are
  // asinh(q) / b and sqrt(1 + q^2) / b (the catenary).
  void centre(double s, double& x, double& z) const {
    const double c = 1 / std::sqrt(1 + a * a), sn = a * c;
    if (s <= ts) {
      x = s * c;
      z = -s * sn;
      return;
    }
    const double u = std::min(s, te) - ts, q = a + b * u;
    x = ts * c + (std::asinh(q) - std::asinh(a)) / b;
    z = -ts * sn - (std::sqrt(1 + q * q) - std::sqrt(1 + a * a)) / b;
    if (s > te) {
      const double cp = 1 / std::sqrt(1 + tan_pad * tan_pad);
      x += (s - te) * cp;
      z -= (s - te) * tan_pad * cp;
    }
  }
  // The along-bed distance of a point (x, z) of the flume's plane: the s whose centre-line point
  // it projects onto along the bed normal. x increases monotonically with s, so bisect on the
  // sign of the tangential offset (to 1e-6 m); beyond the pad's end, continued along it.
  double along(double x, double z) const {
    auto offset = [&](double s) {
      double cx, cz;
      centre(s, cx, cz);
      const double th = theta(s);
      return (x - cx) * std::cos(th) - (z - cz) * std::sin(th);
    };
    double lo = s_top - 50, hi = s_end + 200;
    if (offset(lo) <= 0) return lo + offset(lo);
    if (offset(hi) >= 0) return hi + offset(hi);
    while (hi - lo > 1e-6) {
      const double mid = 0.5 * (lo + hi);
      (offset(mid) > 0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

}  // namespace sekiryu::terrain

// Boulders scattered in a polygon by random sequential addition (largest first): diameters
// drawn from the distribution, then for each boulder up to `tries` uniform positions in the
// polygon's box until its footprint disc clears everything placed before. std::mt19937_64 is
// fully specified by the standard and the draws below are our own arithmetic, so a seed gives
// the same boulders with any compiler and library.
#include "sekiryu/terrain/scatter.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_map>

#include "sekiryu/sim/scene.h"
#include "text_util.h"

namespace sekiryu::terrain {
namespace {

using detail::cat;
using detail::num;

struct Rng {
  std::mt19937_64 g;
  explicit Rng(uint64_t seed) : g(seed) {}
  double uniform() { return double(g() >> 11) * 0x1.0p-53; }  // [0, 1)
  double normal() {  // Box-Muller
    const double u = 1.0 - uniform(), v = uniform();
    return std::sqrt(-2 * std::log(u)) * std::cos(6.283185307179586 * v);
  }
};

double segment_distance(double x, double y, const std::array<double, 2>& a, const std::array<double, 2>& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
  const double t = l2 > 0 ? std::clamp(((x - a[0]) * dx + (y - a[1]) * dy) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(x - a[0] - t * dx, y - a[1] - t * dy);
}

// Distance from (x, y) to the polygon's boundary (every ring, holes included).
double boundary_distance(const Polygon& p, double x, double y) {
  double d = 1e300;
  for (const Ring& r : p.rings)
    for (size_t k = 0; k < r.size(); ++k) d = std::min(d, segment_distance(x, y, r[k], r[(k + 1) % r.size()]));
  return d;
}

bool disc_inside(const Polygon& p, double x, double y, double r) {
  return p.contains(x, y) && boundary_distance(p, x, y) >= r;
}

bool disc_clear_of(const Polygon& p, double x, double y, double r) {
  if (x < p.bounds.xmin - r || x > p.bounds.xmax + r || y < p.bounds.ymin - r || y > p.bounds.ymax + r) return true;
  return !p.contains(x, y) && boundary_distance(p, x, y) >= r;
}

// Largest horizontal distance of a vertex from the centroid (unchanged by a yaw).
double horizontal_radius(const TriMesh& m) {
  const V3 g = m.centroid();
  double r = 0;
  for (const V3& v : m.v) r = std::max(r, std::hypot(v[0] - g[0], v[1] - g[1]));
  return r;
}

struct Disc { double x, y, r; };

}  // namespace

std::vector<Boulder> scatter_boulders(const Dtm& dtm, const Polygon& region, const Polygon* area, const ScatterSpec& s,
                                      double dp, const std::vector<Source>& sources,
                                      const std::vector<Structure>& structures, const std::vector<Boulder>& existing) {
  const std::string who = region.label();
  if (s.count == 0) throw InputError(cat(who, ": the boulder count must be >= 1"));
  if (!(s.d_min > 0) || !(s.d_max >= s.d_min) || !std::isfinite(s.d_max))
    throw InputError(cat(who, ": boulder diameters [", num(s.d_min), ", ", num(s.d_max), "] m: need 0 < min <= max"));
  if (!(s.clearance >= 0)) throw InputError(cat(who, ": clearance = ", num(s.clearance), " m: must be >= 0"));
  if (!(s.density > 0)) throw InputError(cat(who, ": density = ", num(s.density), " kg/m3: must be > 0"));
  if (s.tries < 1) throw InputError(cat(who, ": tries must be >= 1"));
  if (s.count > 1'000'000) throw InputError(cat(who, ": ", std::to_string(s.count), " boulders: at most 1000000"));
  const double amax = std::max({s.axes[0], s.axes[1], s.axes[2]});
  if (!s.shape && !(std::min({s.axes[0], s.axes[1], s.axes[2]}) > 0))
    throw InputError(cat(who, ": ellipsoid axes ", num(s.axes[0]), " ", num(s.axes[1]), " ", num(s.axes[2]), ": must be > 0"));
  const TriMesh base = s.shape ? *s.shape : ellipsoid_mesh(s.axes[0] / amax, s.axes[1] / amax, s.axes[2] / amax);
  const double base_d = bounding_diameter(base), base_rh = horizontal_radius(base);
  const bool round_about_z = !s.shape && s.axes[0] == s.axes[1];

  Rng rng(s.seed);
  // Diameters.
  std::vector<double> d(s.count);
  if (s.distribution == ScatterSpec::Distribution::uniform) {
    for (double& x : d) x = s.d_min + rng.uniform() * (s.d_max - s.d_min);
  } else {
    const double med = s.median > 0 ? s.median : std::sqrt(s.d_min * s.d_max);
    if (!(s.sigma > 0)) throw InputError(cat(who, ": lognormal sigma = ", num(s.sigma), ": must be > 0"));
    for (double& x : d) {
      int n = 0;
      do {
        x = med * std::exp(s.sigma * rng.normal());
        if (++n > 100000)
          throw InputError(cat(who, ": a lognormal of median ", num(med), " m and sigma ", num(s.sigma),
                               " almost never falls in [", num(s.d_min), ", ", num(s.d_max), "] m"));
      } while (x < s.d_min || x > s.d_max);
    }
  }
  std::sort(d.begin(), d.end(), std::greater<>());

  // What the boulders keep clear of (besides each other).
  std::vector<Disc> fixed;
  for (const Boulder& b : existing) {
    const V3 g = b.mesh.centroid();
    fixed.push_back({g[0], g[1], horizontal_radius(b.mesh)});
  }
  const double cell = 2 * base_rh * d.front() / base_d + s.clearance;
  std::unordered_map<int64_t, std::vector<Disc>> grid;
  auto key = [&](int64_t i, int64_t j) { return (i << 32) ^ (j & 0xffffffff); };

  std::vector<Boulder> out;
  size_t failed = 0;
  double footprint = 0;
  const Bounds2& bb = region.bounds;
  for (size_t k = 0; k < d.size(); ++k) {
    const double scale = d[k] / base_d, r = base_rh * scale, draw = 360 * rng.uniform();
    const double yaw = round_about_z ? 0.0 : draw;  // a sphere's or spheroid's yaw changes nothing
    footprint += 3.141592653589793 * r * r;
    bool ok = false;
    for (int t = 0; t < s.tries && !ok; ++t) {
      const double x = bb.xmin + rng.uniform() * (bb.xmax - bb.xmin), y = bb.ymin + rng.uniform() * (bb.ymax - bb.ymin);
      if (!disc_inside(region, x, y, r)) continue;
      if (area && !disc_inside(*area, x, y, r)) continue;
      const int64_t ci = int64_t(std::floor(x / cell)), cj = int64_t(std::floor(y / cell));
      bool clear = true;
      for (int64_t a = ci - 1; a <= ci + 1 && clear; ++a)
        for (int64_t b = cj - 1; b <= cj + 1 && clear; ++b)
          if (const auto it = grid.find(key(a, b)); it != grid.end())
            for (const Disc& o : it->second)
              if (std::hypot(x - o.x, y - o.y) < r + o.r + s.clearance) clear = false;
      for (const Disc& o : fixed)
        if (clear && std::hypot(x - o.x, y - o.y) < r + o.r + s.clearance) clear = false;
      for (const Source& src : sources)
        if (clear && !disc_clear_of(src.shape, x, y, r + s.clearance)) clear = false;
      for (const Structure& st : structures) {
        if (!clear) break;
        if (st.type == Structure::Type::building) {
          clear = disc_clear_of(st.footprint, x, y, r + s.clearance);
        } else {
          const double half = std::max(0.5 * st.thickness, dp * (0.5 * std::sqrt(2.0) + 1e-6));
          clear = st.axis.distance(x, y) >= r + half + s.clearance;
        }
      }
      if (!clear) continue;
      TriMesh m = placed(base, scale, yaw, 0, 0, {x, y, 0});
      bool ground = true;
      for (const V3& v : m.v)
        if (!dtm.elevation(v[0], v[1])) {
          ground = false;
          break;
        }
      if (!ground) continue;
      ok = true;
      grid[key(ci, cj)].push_back({x, y, r});
      Boulder b;
      b.mesh = std::move(m);
      if (!s.shape) b.mesh.file = cat("(ellipsoid ", num(s.axes[0] / amax), ":", num(s.axes[1] / amax), ":", num(s.axes[2] / amax), ")");
      b.density = s.density;
      b.diameter = d[k];
      b.label = cat(who, " boulder ", std::to_string(out.size()));
      out.push_back(std::move(b));
    }
    if (!ok) ++failed;
  }
  if (failed > 0)
    throw InputError(cat(who, ": only ", std::to_string(out.size()), " of ", std::to_string(s.count),
                         " boulders fit (diameters ", num(d.back()), " - ", num(d.front()), " m, clearance ", num(s.clearance),
                         " m, ", std::to_string(s.tries), " random positions each; the polygon holds ", num(region.area),
                         " m2, the boulders' footprints ", num(footprint),
                         " m2): lower the count or the diameters, or widen the polygon"));
  return out;
}

}  // namespace sekiryu::terrain

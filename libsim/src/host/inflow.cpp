// Hydrograph inlets: the plan (engine/inflow.h).
#include "../engine/inflow.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "sph/eos.h"

namespace sekiryu::detail {
namespace {

// The hydrograph's linear pieces, Q = 0 outside [t_first, t_last].
double piece_volume(double t0, double q0, double t1, double q1, double t) {  // integral over [t0, min(t, t1)]
  if (t <= t0) return 0;
  const double te = std::min(t, t1);
  const double qe = t1 > t0 ? q0 + (q1 - q0) * (te - t0) / (t1 - t0) : q0;
  return 0.5 * (q0 + qe) * (te - t0);
}

// The top of the terrain (fixed boundary and held bed particles) near a point in plan: the highest
// particle within 0.75 dp horizontally (a DTM's particle columns stand dp apart, so at least one is
// that close to any point over the terrain). Columns hashed on a dp grid.
class Surface {
 public:
  Surface(const ParticleSet& ps, double dp, int dim) : dp_(dp), dim_(dim) {
    for (size_t i = 0; i < ps.size(); ++i) {
      const uint8_t k = ps.kind[i];
      if (k != uint8_t(Kind::boundary_fixed) && k != uint8_t(Kind::bed)) continue;
      const Vec3d& p = ps.pos[i];
      auto& col = cells_[key(cell(p.x), dim_ == 3 ? cell(p.y) : 0)];
      bool found = false;
      for (Vec3d& c : col)
        if (std::abs(c.x - p.x) < 1e-6 * dp_ && std::abs(c.y - p.y) < 1e-6 * dp_) {
          c.z = std::max(c.z, p.z);
          found = true;
          break;
        }
      if (!found) col.push_back(p);
    }
  }
  // NaN where no terrain particle is near.
  double top(double x, double y) const {
    const double r2 = 0.5625 * dp_ * dp_;
    double z = std::numeric_limits<double>::quiet_NaN();
    const int64_t cx = cell(x), cy = dim_ == 3 ? cell(y) : 0;
    for (int64_t a = -1; a <= 1; ++a)
      for (int64_t b = (dim_ == 3 ? -1 : 0); b <= (dim_ == 3 ? 1 : 0); ++b) {
        const auto it = cells_.find(key(cx + a, cy + b));
        if (it == cells_.end()) continue;
        for (const Vec3d& c : it->second) {
          const double dx = c.x - x, dy = dim_ == 3 ? c.y - y : 0.0;
          if (dx * dx + dy * dy <= r2 && !(c.z <= z)) z = c.z;
        }
      }
    return z;
  }

 private:
  int64_t cell(double v) const { return int64_t(std::floor(v / dp_)); }
  static int64_t key(int64_t a, int64_t b) { return (a << 32) ^ (b & 0xffffffffLL); }
  double dp_;
  int dim_;
  std::unordered_map<int64_t, std::vector<Vec3d>> cells_;
};

Vec3d unit(Vec3d v) { return v * (1.0 / std::sqrt(norm2(v))); }

std::string where(const SceneConfig& s, const Inlet& in, size_t i) {
  return (in.line.empty() ? s.file : in.line) + ": inlets[" + std::to_string(i) + "] '" + in.name + "'";
}
std::string xy(Vec3d p) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.6g, %.6g)", p.x, p.y);
  return b;
}

// Buffer slabs between s = -n dp and the section.
int buffer_slabs(const Derived& d, double dp) { return int(std::ceil(2.0 * d.h / dp - 1e-9)); }

}  // namespace

double inlet_volume(const Inlet& in, double t) {
  double v = 0;
  const auto& h = in.hydrograph;
  for (size_t k = 0; k + 1 < h.size(); ++k) v += piece_volume(h[k][0], h[k][1], h[k + 1][0], h[k + 1][1], t);
  return v;
}

double inlet_speed_max(const SceneConfig& s) {
  double u = 0;
  for (const Inlet& in : s.inlets) u = std::max(u, in.speed);
  return u;
}

double inlet_depth_max(const SceneConfig& s) {
  double d = 0;
  for (const Inlet& in : s.inlets) {
    const double w = s.dimension == 3 ? std::sqrt(norm2(in.to - in.from)) : 1.0;
    double q = 0;
    for (const auto& p : in.hydrograph) q = std::max(q, p[1]);
    d = std::max(d, q / (in.speed * std::max(w, s.dp)));
  }
  return d;
}

InflowPlan plan_inflow(const SceneConfig& s, const Derived& d, const ParticleSet& ps) {
  InflowPlan plan;
  if (s.inlets.empty()) return plan;
  const double dp = s.dp;
  const int dim = s.dimension;
  plan.dp = dp;
  plan.particle_volume = std::pow(dp, dim);
  plan.rho_buffer = float(s.eos.rho0);
  plan.c0 = d.c0;
  plan.gamma = s.eos.gamma;
  const int nb = buffer_slabs(d, dp);
  const Surface surface(ps, dp, dim);
  for (size_t i = 0; i < s.inlets.size(); ++i) {
    const Inlet& in = s.inlets[i];
    InletPlan ip;
    ip.material = uint8_t(in.material_index);
    ip.group = uint8_t(s.motions.size() + i);
    ip.speed = in.speed;
    ip.rho_fluid = float(s.materials.empty() ? s.eos.rho0 : s.materials[size_t(in.material_index)].rho0);
    const Vec3d w = in.to - in.from;
    const double width = dim == 3 ? std::sqrt(norm2(w)) : 1.0;
    const int ncol = dim == 3 ? std::max(1, int(std::lround(width / dp))) : 1;
    std::vector<Vec3d> at(static_cast<size_t>(ncol));
    for (int j = 0; j < ncol; ++j) at[size_t(j)] = dim == 3 ? in.from + w * ((j + 0.5) / ncol) : Vec3d{in.from.x, 0, 0};
    // The horizontal direction: the scene's, or the section's normal, downhill.
    Vec3d dh = norm2(in.direction) > 0 ? unit(in.direction) : dim == 3 ? unit(Vec3d{-w.y, w.x, 0}) : Vec3d{1, 0, 0};
    const double reach = nb * dp;
    const size_t nc = static_cast<size_t>(ncol);
    std::vector<double> z0(nc), zu(nc), zd(nc);
    for (int j = 0; j < ncol; ++j) {
      const Vec3d p = at[size_t(j)];
      z0[size_t(j)] = surface.top(p.x, p.y);
      if (std::isnan(z0[size_t(j)]))
        throw InputError(where(s, in, i) + ": no terrain under the section at " + xy(p) +
                         " (no fixed boundary or bed particle within 0.75 dp): put from/to over the terrain");
      zu[size_t(j)] = surface.top(p.x - reach * dh.x, p.y - reach * dh.y);
      zd[size_t(j)] = surface.top(p.x + reach * dh.x, p.y + reach * dh.y);
    }
    // The mean slope along dh over the buffer's length each side (one-sided where the terrain ends).
    double rise = 0;
    int n = 0;
    for (int j = 0; j < ncol; ++j) {
      const size_t k = size_t(j);
      if (!std::isnan(zu[k]) && !std::isnan(zd[k])) rise += (zd[k] - zu[k]) / (2 * reach);
      else if (!std::isnan(zd[k])) rise += (zd[k] - z0[k]) / reach;
      else if (!std::isnan(zu[k])) rise += (z0[k] - zu[k]) / reach;
      else continue;
      ++n;
    }
    double slope = n ? rise / n : 0.0;
    if (norm2(in.direction) == 0 && slope > 0) {  // the normal's other side is downhill
      dh = dh * -1.0;
      slope = -slope;
    }
    ip.along = unit(Vec3d{dh.x, dh.y, slope});
    ip.across = unit(Vec3d{0, 0, 1} - ip.along * ip.along.z);
    ip.velocity = to_float(ip.along * in.speed);
    ip.gn = std::abs(dot(s.gravity, ip.across));
    for (int j = 0; j < ncol; ++j) ip.base.push_back(Vec3d{at[size_t(j)].x, at[size_t(j)].y, z0[size_t(j)]} + ip.across * dp);
    // The deepest slab, and the buffer's extent: inside the domain.
    double qmax = 0;
    for (const auto& p : in.hydrograph) qmax = std::max(qmax, p[1]);
    const double depth = std::ceil(qmax * dp / in.speed / plan.particle_volume / ncol + 1) * dp;
    for (const Vec3d& b : ip.base)
      for (const Vec3d& q : {b - ip.along * (reach + dp), b + ip.across * depth + ip.along * dp}) {
        const bool inside = q.x >= d.domain_min.x && q.x < d.domain_max.x && q.z >= d.domain_min.z && q.z < d.domain_max.z &&
                            (dim == 2 || (q.y >= d.domain_min.y && q.y < d.domain_max.y));
        if (!inside) {
          std::ostringstream os;
          os << where(s, in, i) << ": the inflow's buffer (" << nb << " slabs upstream of the section, up to " << depth
             << " m deep) reaches (" << q.x << ", " << q.y << ", " << q.z << ") m, outside the domain ("
             << d.domain_min.x << ", " << d.domain_min.y << ", " << d.domain_min.z << ") .. (" << d.domain_max.x << ", "
             << d.domain_max.y << ", " << d.domain_max.z << ") m: move the section inside or enlarge domain.min/max";
          throw InputError(os.str());
        }
      }
    // The slabs due by the end time.
    const double tau = dp / in.speed;
    for (long k = 0;; ++k) {
      InflowSlab sl;
      sl.inlet = uint16_t(i);
      sl.t_cross = (double(k) + 0.5) * tau;
      sl.t_emit = sl.t_cross - nb * tau;
      if (sl.t_emit > s.t_end) break;
      const double a = std::round(inlet_volume(in, double(k) * tau) / plan.particle_volume);
      const double b = std::round(inlet_volume(in, double(k + 1) * tau) / plan.particle_volume);
      sl.count = uint32_t(std::max(0.0, b - a));
      if (sl.count) plan.slabs.push_back(sl);
    }
    plan.inlets.push_back(std::move(ip));
  }
  std::stable_sort(plan.slabs.begin(), plan.slabs.end(),
                   [](const InflowSlab& a, const InflowSlab& b) { return a.t_emit < b.t_emit; });
  uint64_t off = 0;
  for (InflowSlab& sl : plan.slabs) {
    sl.offset = uint32_t(off);
    off += sl.count;
  }
  if (off > uint64_t(std::numeric_limits<uint32_t>::max() / 2))
    throw InputError(s.file + ": the inlets would feed " + std::to_string(off) + " particles by time.end (at most 2.1e9)");
  plan.particles = size_t(off);
  return plan;
}

void slab_particles(const InflowPlan& p, const InflowSlab& slab, double t, std::vector<Vec3d>& pos, std::vector<float>& rho) {
  const InletPlan& ip = p.inlets[slab.inlet];
  const uint32_t ncol = uint32_t(ip.base.size());
  const uint32_t layers = (slab.count + ncol - 1) / ncol;
  const uint32_t last = slab.count - (layers - 1) * ncol;  // particles in the top layer, spread evenly across
  std::vector<uint32_t> top(last);
  std::vector<uint32_t> height(ncol, layers - 1);
  for (uint32_t q = 0; q < last; ++q) {
    top[q] = uint32_t((q + 0.5) * ncol / last);
    height[top[q]] = layers;
  }
  const double s = ip.speed * (t - slab.t_cross);  // <= 0 in the buffer
  const auto eos = sph::TaitT<double>::make(p.rho_buffer, p.c0, p.gamma);
  auto put = [&](uint32_t col, uint32_t layer) {
    pos.push_back(ip.base[col] + ip.along * s + ip.across * (layer * p.dp));
    rho.push_back(float(eos.density(double(ip.rho_fluid) * ip.gn * (height[col] - layer - 0.5) * p.dp)));
  };
  for (uint32_t l = 0; l + 1 < layers; ++l)
    for (uint32_t j = 0; j < ncol; ++j) put(j, l);
  for (uint32_t q = 0; q < last; ++q) put(top[q], layers - 1);
}

}  // namespace sekiryu::detail

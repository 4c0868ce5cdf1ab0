// Gauges from one snapshot: point, wall-force and section readings, and the wall pressure map
// (docs/products.md, "Gauges").
#include "sekiryu/post/gauges.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "sekiryu/sim/scene.h"   // Kind
#include "sph/kernels.h"
#include "sph/momentum.h"

namespace sekiryu::post {

namespace {

// The run's kernel (physics/sph/kernels.h) in double.
class RunKernel {
 public:
  RunKernel(KernelKind kind, double h, int dim)
      : cubic_(kind == KernelKind::cubic), wendland_(sph::WendlandC2T<double>::make(h, dim)),
        cubic_spline_(sph::CubicSplineT<double>::make(h, dim)) {}
  double w(double r) const { return cubic_ ? cubic_spline_.w(r) : wendland_.w(r); }
  double fac(double r) const { return cubic_ ? cubic_spline_.fac(r) : wendland_.fac(r); }  // (dW/dr)/r

 private:
  bool cubic_;
  sph::WendlandC2T<double> wendland_;
  sph::CubicSplineT<double> cubic_spline_;
};

// The pressure force of wall particle b on fluid particle a along n, as the solver's momentum
// equation applies it (2.36): m_a m_b (p_a + p_b) / (rho_a rho_b) grad_a W_ab . n, with the
// fluid's own material mass and EOS and the wall's the scene's (eos.rho0, the uniform mass).
double wall_pair_force(const ParticleSet& p, size_t a, size_t b, double pb, const Vec3d& r_ab, const Vec3d& n,
                       const SnapshotMeta& m, const GaugeEos& eos, const RunKernel& k) {
  const double pa = particle_pressure(p, a, m, eos);
  const double ma = eos.mass_of(p.material[a], m);
  const double f = ma * sph::pressure_pair_factor<double>(m.mass, pa, pb, p.rho[a], p.rho[b]);
  return f * k.fac(std::sqrt(norm2(r_ab))) * dot(r_ab, n);
}

bool is_boundary(uint8_t k) {
  return k == uint8_t(Kind::boundary_fixed) || k == uint8_t(Kind::boundary_moving);
}

}  // namespace

PointReading evaluate(const PointGauge& g, const ParticleSet& p, const SnapshotMeta& m,
                      const GaugeEos& eos) {
  const int dim = m.dimension;
  const double h = m.h, dp = m.dp, support = 2 * h;
  const RunKernel kernel(eos.kernel, h, dim);
  PointReading out;
  double den = 0, pn = 0, pwn = 0;
  Vec3d vn{};
  double top_fluid = -std::numeric_limits<double>::infinity();
  std::vector<double> bed;  // boundary z in the column
  bed.reserve(16);
  for (size_t i = 0; i < p.size(); ++i) {
    const double dx = p.pos[i].x - g.x, dy = dim == 2 ? 0.0 : p.pos[i].y - g.y,
                 dz = p.pos[i].z - g.z;
    const bool fluid = p.kind[i] == uint8_t(Kind::fluid);
    // The SPH continuum: the flow and the held bed (its particles carry density and pressure).
    const bool continuum = fluid || p.kind[i] == uint8_t(Kind::bed);
    // Column: horizontal distance below dp.
    const double hor2 = dx * dx + dy * dy;
    if (hor2 < dp * dp) {
      if (fluid) top_fluid = std::max(top_fluid, p.pos[i].z);
      else if (is_boundary(p.kind[i])) bed.push_back(p.pos[i].z);
    }
    if (!continuum) continue;
    const double r = std::sqrt(hor2 + dz * dz);
    if (r >= support) continue;
    const double w = kernel.w(r) * eos.mass_of(p.material[i], m) / p.rho[i];
    const double pi = particle_pressure(p, i, m, eos);
    den += w;
    pn += w * pi;
    // The transported field where the run has one (materials[].pore_pressure), else 3.16's
    // estimate p_w = p rho_w / rho_sat.
    pwn += w * (p.pore_pressure.empty() ? pi * eos.pore_ratio_of(p.material[i]) : double(p.pore_pressure[i]));
    vn += to_double(p.vel[i]) * w;
    ++out.neighbours;
  }
  if (den > 0) {
    out.pressure = pn / den;
    out.pore_pressure = pwn / den;
    out.velocity = vn * (1.0 / den);
  }
  if (std::isfinite(top_fluid)) {
    double top_bed = -std::numeric_limits<double>::infinity();
    for (double z : bed)
      if (z < top_fluid) top_bed = std::max(top_bed, z);
    // (top fluid + dp/2) - (top bed + dp/2)
    out.depth = std::isfinite(top_bed) ? top_fluid - top_bed : std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

namespace {

double pair_force(const WallForceGauge& g, const ParticleSet& p, const SnapshotMeta& m, const GaugeEos& eos) {
  const int dim = m.dimension;
  const double s = 2 * m.h;
  const Vec3d n = g.normal * (1.0 / std::sqrt(norm2(g.normal)));
  auto in_box = [&](const Vec3d& x, double pad) {
    return x.x >= g.min.x - pad && x.x <= g.max.x + pad && x.z >= g.min.z - pad && x.z <= g.max.z + pad &&
           (dim == 2 || (x.y >= g.min.y - pad && x.y <= g.max.y + pad));
  };
  // Only fluid within 2h of the box can push on it: one pass picks them, then all pairs.
  std::vector<size_t> fluid, wall;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == uint8_t(Kind::fluid) && in_box(p.pos[i], s)) fluid.push_back(i);
    else if (is_boundary(p.kind[i]) && in_box(p.pos[i], 0)) wall.push_back(i);
  }
  const RunKernel k(eos.kernel, m.h, dim);
  double f = 0;
  for (const size_t b : wall) {
    const double pb = tait_pressure(p.rho[b], m.rho0, eos);
    for (const size_t a : fluid) {
      Vec3d r = p.pos[a] - p.pos[b];
      if (dim == 2) r.y = 0;
      const double r2 = norm2(r);
      if (r2 >= s * s || r2 <= 0) continue;
      f += wall_pair_force(p, a, b, pb, r, n, m, eos, k);
    }
  }
  return f;
}

}  // namespace

namespace {

// The fluid particles within `pad` of a box, binned on cells of `cell` for neighbour queries.
struct FluidBins {
  Vec3d lo{};
  double cell = 1;
  long n[3] = {1, 1, 1};
  std::vector<size_t> start, idx;  // counting sort: cell k holds idx[start[k] .. start[k + 1])
  FluidBins(const ParticleSet& p, const Vec3d& bmin, const Vec3d& bmax, double pad, double cell_size, int dim)
      : cell(cell_size) {
    lo = {bmin.x - pad, dim == 2 ? 0.0 : bmin.y - pad, bmin.z - pad};
    const Vec3d hi{bmax.x + pad, dim == 2 ? 0.0 : bmax.y + pad, bmax.z + pad};
    const double ext[3] = {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
    for (int a = 0; a < 3; ++a) n[a] = std::max(1L, std::min(long(1) << 20, long(std::floor(ext[a] / cell)) + 1));
    while (double(n[0]) * n[1] * n[2] > 5e7) {  // a huge box: coarser bins
      cell *= 2;
      for (int a = 0; a < 3; ++a) n[a] = std::max(1L, long(std::floor(ext[a] / cell)) + 1);
    }
    std::vector<long> key;
    std::vector<size_t> which;
    for (size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != uint8_t(Kind::fluid)) continue;
      const Vec3d& x = p.pos[i];
      if (x.x < lo.x || x.x > hi.x || x.z < lo.z || x.z > hi.z || (dim != 2 && (x.y < lo.y || x.y > hi.y))) continue;
      which.push_back(i);
      key.push_back(cell_of(dim == 2 ? Vec3d{x.x, 0.0, x.z} : x));
    }
    start.assign(size_t(n[0] * n[1] * n[2]) + 1, 0);
    for (const long k : key) ++start[size_t(k) + 1];
    for (size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
    idx.resize(which.size());
    std::vector<size_t> fill(start.begin(), start.end() - 1);
    for (size_t q = 0; q < which.size(); ++q) idx[fill[size_t(key[q])]++] = which[q];
  }
  long coord(double v, double l, int a) const {
    return std::clamp(long(std::floor((v - l) / cell)), 0L, n[a] - 1);
  }
  long cell_of(const Vec3d& x) const {
    return (coord(x.z, lo.z, 2) * n[1] + coord(x.y, lo.y, 1)) * n[0] + coord(x.x, lo.x, 0);
  }
  // Calls f(i) for every binned fluid particle in the cells that touch the ball (x, r).
  template <class F> void near(const Vec3d& x, double r, int dim, F&& f) const {
    const long c0 = coord(x.x - r, lo.x, 0), c1 = coord(x.x + r, lo.x, 0);
    const long b0 = dim == 2 ? 0 : coord(x.y - r, lo.y, 1), b1 = dim == 2 ? 0 : coord(x.y + r, lo.y, 1);
    const long a0 = coord(x.z - r, lo.z, 2), a1 = coord(x.z + r, lo.z, 2);
    for (long a = a0; a <= a1; ++a)
      for (long b = b0; b <= b1; ++b)
        for (long c = c0; c <= c1; ++c) {
          const size_t k = size_t((a * n[1] + b) * n[0] + c);
          for (size_t q = start[k]; q < start[k + 1]; ++q) f(idx[q]);
        }
  }
};

// Two unit tangents of the face (t2 = 0 in 2-D, where the face runs in the x-z plane).
void tangents(const Vec3d& n, int dim, Vec3d& t1, Vec3d& t2) {
  if (dim == 2) {
    t1 = Vec3d{n.z, 0.0, -n.x};
    const double l = std::sqrt(norm2(t1));
    t1 = l > 0 ? t1 * (1.0 / l) : Vec3d{0, 0, 1};
    t2 = Vec3d{0, 0, 0};
    return;
  }
  const Vec3d a = std::abs(n.x) <= std::abs(n.y) && std::abs(n.x) <= std::abs(n.z) ? Vec3d{1, 0, 0}
                  : std::abs(n.y) <= std::abs(n.z)                               ? Vec3d{0, 1, 0}
                                                                                 : Vec3d{0, 0, 1};
  Vec3d c{n.y * a.z - n.z * a.y, n.z * a.x - n.x * a.z, n.x * a.y - n.y * a.x};
  t1 = c * (1.0 / std::sqrt(norm2(c)));
  t2 = Vec3d{n.y * t1.z - n.z * t1.y, n.z * t1.x - n.x * t1.z, n.x * t1.y - n.y * t1.x};
}

}  // namespace

std::vector<WallPatch> wall_pressure_map(const WallForceGauge& g, const ParticleSet& p, const SnapshotMeta& m,
                                         const GaugeEos& eos) {
  const int dim = m.dimension;
  const double dp = m.dp, h = m.h, s = 2 * h;
  const Vec3d n = g.normal * (1.0 / std::sqrt(norm2(g.normal)));
  Vec3d t1, t2;
  tangents(n, dim, t1, t2);
  auto in_box = [&](const Vec3d& x) {
    return x.x >= g.min.x && x.x <= g.max.x && x.z >= g.min.z && x.z <= g.max.z &&
           (dim == 2 || (x.y >= g.min.y && x.y <= g.max.y));
  };
  // Patches: boundary particles by (floor(x . t / dp + 1/4)), which is stable for particles on
  // either lattice, k dp or (k + 1/2) dp.
  std::map<std::pair<long, long>, size_t> at;
  std::vector<WallPatch> out;
  std::vector<double> depth;  // x . n of the patch's fluid-facing particle
  std::vector<std::pair<size_t, size_t>> members;  // (boundary particle, patch)
  for (size_t i = 0; i < p.size(); ++i) {
    if (!is_boundary(p.kind[i]) || !in_box(p.pos[i])) continue;
    Vec3d x = p.pos[i];
    if (dim == 2) x.y = 0;
    const long a = long(std::floor(dot(x, t1) / dp + 0.25)), b = dim == 2 ? 0 : long(std::floor(dot(x, t2) / dp + 0.25));
    auto [it, fresh] = at.try_emplace({a, b}, out.size());
    if (fresh) {
      WallPatch w;
      w.i = a;
      w.j = b;
      out.push_back(w);
      depth.push_back(std::numeric_limits<double>::infinity());
    }
    const size_t k = it->second;
    ++out[k].particles;
    const double d = dot(x, n);
    if (d < depth[k]) {
      depth[k] = d;
      out[k].face = x - n * (0.5 * dp);
    }
    members.emplace_back(i, k);
  }
  if (out.empty()) return out;
  const FluidBins bins(p, g.min - Vec3d{dp, dp, dp}, g.max + Vec3d{dp, dp, dp}, s, s, dim);
  const RunKernel kern(eos.kernel, h, dim);
  auto sep = [&](const Vec3d& a, const Vec3d& b) {
    Vec3d r = a - b;
    if (dim == 2) r.y = 0;
    return r;
  };
  // Fluid pressure at each face point.
  for (WallPatch& w : out) {
    double den = 0, num = 0;
    bins.near(w.face, s, dim, [&](size_t i) {
      const double r = std::sqrt(norm2(sep(p.pos[i], w.face)));
      if (r >= s) return;
      const double wt = kern.w(r) * eos.mass_of(p.material[i], m) / p.rho[i];
      den += wt;
      num += wt * particle_pressure(p, i, m, eos);
    });
    w.pressure = den > 0 ? num / den : 0.0;
  }
  // Pair force on every boundary particle of each patch.
  const double area = dim == 2 ? dp : dp * dp;
  for (const auto& [b, k] : members) {
    const double pb = tait_pressure(p.rho[b], m.rho0, eos);
    double f = 0;
    bins.near(p.pos[b], s, dim, [&](size_t a) {
      const Vec3d r = sep(p.pos[a], p.pos[b]);
      const double r2 = norm2(r);
      if (r2 >= s * s || r2 <= 0) return;
      f += wall_pair_force(p, a, b, pb, r, n, m, eos, kern);
    });
    out[k].pair_pressure += f / area;
  }
  return out;
}

WallReading evaluate(const WallForceGauge& g, const ParticleSet& p, const SnapshotMeta& m,
                     const GaugeEos& eos) {
  const int dim = m.dimension;
  const double area = dim == 2 ? m.dp : m.dp * m.dp;
  WallReading out;
  double psum = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!is_boundary(p.kind[i])) continue;
    const Vec3d& x = p.pos[i];
    if (x.x < g.min.x || x.x > g.max.x || x.z < g.min.z || x.z > g.max.z) continue;
    if (dim != 2 && (x.y < g.min.y || x.y > g.max.y)) continue;
    psum += tait_pressure(p.rho[i], m.rho0, eos);
    ++out.particles;
  }
  // The normal only sets the sign convention of the input; the force is along it.
  out.force = psum * area;
  out.pair_force = pair_force(g, p, m, eos);
  out.mean_pressure = out.particles ? psum / out.particles : 0.0;
  return out;
}

SectionReading evaluate(const SectionGauge& g, const ParticleSet& p, const SnapshotMeta& m,
                        const ParticleSet* prev, double prev_time, const GaugeEos* eos) {
  // A particle's volume is its material's mass over its density.
  auto mass = [&](size_t i) { return eos ? eos->mass_of(p.material[i], m) : m.mass; };
  const int dim = m.dimension;
  const Vec3d n = g.normal * (1.0 / std::sqrt(norm2(g.normal)));
  auto inside = [&](const Vec3d& x) {
    return x.x >= g.min.x && x.x <= g.max.x && x.z >= g.min.z && x.z <= g.max.z &&
           (dim == 2 || (x.y >= g.min.y && x.y <= g.max.y));
  };
  auto dist = [&](const Vec3d& x) {
    const Vec3d r = x - g.point;
    return r.x * n.x + (dim == 2 ? 0.0 : r.y * n.y) + r.z * n.z;
  };
  SectionReading out;
  const double half = 0.5 * m.dp;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != uint8_t(Kind::fluid) || !inside(p.pos[i])) continue;
    if (std::abs(dist(p.pos[i])) >= half) continue;
    const Vec3d v = to_double(p.vel[i]);
    const double vn = v.x * n.x + (dim == 2 ? 0.0 : v.y * n.y) + v.z * n.z;
    out.flux += mass(i) / p.rho[i] * vn / m.dp;
    out.mass_flux += mass(i) * vn / m.dp;
    ++out.in_slab;
  }
  if (!prev || !(m.time > prev_time)) {
    out.crossing = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  // Snapshots are in id order, but match by id so a reordered file still pairs particles.
  std::vector<long> at;
  for (size_t j = 0; j < prev->size(); ++j) {
    if (prev->id[j] >= at.size()) at.resize(size_t(prev->id[j]) + 1, -1);
    at[prev->id[j]] = long(j);
  }
  double vol = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != uint8_t(Kind::fluid) || p.id[i] >= at.size() || at[p.id[i]] < 0) continue;
    const Vec3d& x0 = prev->pos[size_t(at[p.id[i]])];
    const Vec3d& x1 = p.pos[i];
    const double d0 = dist(x0), d1 = dist(x1);
    const int sign = (d0 < 0 && d1 >= 0) ? 1 : (d0 >= 0 && d1 < 0) ? -1 : 0;
    if (!sign) continue;
    const double t = d0 / (d0 - d1);  // where the straight path meets the plane
    if (!inside(x0 + (x1 - x0) * t)) continue;
    vol += sign * mass(i) / p.rho[i];
    out.crossed += sign;
  }
  out.crossing = vol / (m.time - prev_time);
  return out;
}

}  // namespace sekiryu::post

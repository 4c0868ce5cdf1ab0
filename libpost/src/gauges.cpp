// Gauges from snapshots (docs/products.md, "Gauges").
#include "sekiryu/post/gauges.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "sekiryu/post/run_files.h"
#include "sekiryu/post/table.h"
#include "sekiryu/post/vtk_writer.h"
#include "sekiryu/sim/engine.h"  // derive
#include "sekiryu/sim/scene.h"   // InputError, load_scene
#include "sekiryu/sim/snapshot_io.h"
#include "sph/kernels.h"
#include "sph/momentum.h"

namespace sekiryu::post {
namespace fs = std::filesystem;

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

void check_eos(const GaugeEos& eos) {
  if (!(eos.c0 > 0) || !std::isfinite(eos.c0))
    throw InputError("gauges: the speed of sound c0 must be > 0 (got " + std::to_string(eos.c0) + ")");
  if (!(eos.gamma > 0)) throw InputError("gauges: gamma must be > 0");
}

std::vector<std::string> snapshots_of(const std::string& run_dir) {
  fs::path dir = fs::path(run_dir) / "snapshots";
  if (!fs::is_directory(dir)) dir = fs::path(run_dir);
  std::vector<std::string> snaps;
  std::error_code ec;
  if (fs::is_directory(dir, ec))
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (e.is_regular_file() && name.rfind("snap_", 0) == 0 && e.path().extension() == ".h5")
        snaps.push_back(e.path().string());
    }
  std::sort(snaps.begin(), snaps.end());
  if (snaps.empty()) throw InputError("no snapshots (snap_NNNN.h5) in '" + dir.string() + "'");
  return snaps;
}

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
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
    pwn += w * pi * eos.pore_ratio_of(p.material[i]);  // 3.16: p_w = p rho_w / rho_sat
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

namespace {

void check_names(const GaugeSet& gauges) {
  std::set<std::string> names;
  auto check_name = [&](const std::string& n) {
    if (n.empty()) throw InputError("gauges: a gauge has an empty name");
    if (n.find_first_of("/\\") != std::string::npos)
      throw InputError("gauges: gauge name '" + n + "' holds a path separator");
    if (!names.insert(n).second) throw InputError("gauges: two gauges are named '" + n + "'");
  };
  for (const auto& g : gauges.points) check_name(g.name);
  for (const auto& g : gauges.walls) {
    check_name(g.name);
    if (!(norm2(g.normal) > 0)) throw InputError("gauges: wall gauge '" + g.name + "' has a zero normal");
    if (g.min.x > g.max.x || g.min.y > g.max.y || g.min.z > g.max.z)
      throw InputError("gauges: wall gauge '" + g.name + "' has min > max");
  }
  for (const auto& g : gauges.sections) {
    check_name(g.name);
    if (!(norm2(g.normal) > 0)) throw InputError("gauges: section '" + g.name + "' has a zero normal");
    if (g.min.x > g.max.x || g.min.y > g.max.y || g.min.z > g.max.z)
      throw InputError("gauges: section '" + g.name + "' has min > max");
  }
}

}  // namespace

std::vector<std::string> write_gauges(const std::string& run_dir, const std::string& out_dir,
                                      const GaugeSet& gauges, const GaugeEos& eos, const GaugeOutput& output) {
  check_eos(eos);
  check_names(gauges);
  const std::vector<std::string> snaps = snapshots_of(run_dir);

  std::vector<Table> tables;
  for (const auto& g : gauges.points)
    tables.push_back({g.name, {"time_s", "pressure_Pa", "vx_m_s", "vy_m_s", "vz_m_s", "depth_m", "neighbours",
                               "pore_pressure_Pa"}, {}});
  for (const auto& g : gauges.walls)
    tables.push_back({g.name, {"time_s", "force_N_or_N_per_m", "mean_pressure_Pa", "particles", "pair_force_N_or_N_per_m"}, {}});
  for (const auto& g : gauges.sections)
    tables.push_back({g.name, {"time_s", "discharge_flux_m3_s", "discharge_crossing_m3_s", "mass_flux_kg_s",
                               "particles_in_slab", "particles_crossed"}, {}});
  // Wall maps: per wall, per patch, the peak of each pressure and when it came.
  struct Peak {
    WallPatch w;
    double p = -std::numeric_limits<double>::infinity(), tp = std::numeric_limits<double>::quiet_NaN();
    double pp = -std::numeric_limits<double>::infinity(), tpp = std::numeric_limits<double>::quiet_NaN();
  };
  std::vector<std::map<std::pair<long, long>, Peak>> peaks(output.wall_maps ? gauges.walls.size() : 0);
  ParticleSet prev;
  double prev_time = 0;
  for (size_t k = 0; k < snaps.size(); ++k) {
    SnapshotMeta m;
    ParticleSet p = read_run_snapshot(snaps[k], &m);  // InputError naming the file
    if (!(m.h > 0) || !(m.dp > 0) || !(m.mass > 0) || !(m.rho0 > 0))
      throw InputError(snaps[k] + ": snapshot metadata lacks h, dp, mass or rho0");
    size_t t = 0;
    for (const auto& g : gauges.points) {
      const PointReading r = evaluate(g, p, m, eos);
      tables[t++].rows.push_back({m.time, r.pressure, r.velocity.x, r.velocity.y, r.velocity.z, r.depth,
                                  double(r.neighbours), r.pore_pressure});
    }
    for (size_t w = 0; w < gauges.walls.size(); ++w) {
      const WallForceGauge& g = gauges.walls[w];
      const WallReading r = evaluate(g, p, m, eos);
      tables[t++].rows.push_back({m.time, r.force, r.mean_pressure, double(r.particles), r.pair_force});
      if (!output.wall_maps) continue;
      for (const WallPatch& patch : wall_pressure_map(g, p, m, eos)) {
        Peak& e = peaks[w][{patch.i, patch.j}];
        if (std::isnan(e.tp)) e.w = patch;
        if (patch.pressure > e.p) {
          e.p = patch.pressure;
          e.tp = m.time;
          e.w.face = patch.face;  // where the patch was then (a moving wall moves)
        }
        if (patch.pair_pressure > e.pp) {
          e.pp = patch.pair_pressure;
          e.tpp = m.time;
        }
        e.w.particles = std::max(e.w.particles, patch.particles);
      }
    }
    for (const auto& g : gauges.sections) {
      const SectionReading r = evaluate(g, p, m, k ? &prev : nullptr, prev_time, &eos);
      tables[t++].rows.push_back({m.time, r.flux, r.crossing, r.mass_flux, double(r.in_slab), double(r.crossed)});
    }
    if (!gauges.sections.empty()) {
      prev = std::move(p);
      prev_time = m.time;
    }
  }

  // Map tables: one row per patch (sorted by patch index), and the same as VTK points.
  std::vector<Table> maps;
  std::vector<std::vector<Vec3d>> map_points;
  for (size_t w = 0; w < peaks.size(); ++w) {
    Table t{gauges.walls[w].name + "_pressure_map",
            {"i", "j", "x_m", "y_m", "z_m", "peak_pressure_Pa", "peak_time_s", "peak_pair_pressure_Pa",
             "pair_peak_time_s", "particles"},
            {}};
    std::vector<Vec3d> pts;
    for (const auto& [key, e] : peaks[w]) {
      t.rows.push_back({double(e.w.i), double(e.w.j), e.w.face.x, e.w.face.y, e.w.face.z, e.p, e.tp, e.pp, e.tpp,
                        double(e.w.particles)});
      pts.push_back(e.w.face);
    }
    maps.push_back(std::move(t));
    map_points.push_back(std::move(pts));
  }
  std::vector<std::string> finals;
  for (const auto& t : tables) finals.push_back((fs::path(out_dir) / ("gauges_" + t.name + ".csv")).string());
  for (const auto& t : maps) {
    finals.push_back((fs::path(out_dir) / ("gauges_" + t.name + ".csv")).string());
    finals.push_back((fs::path(out_dir) / ("gauges_" + t.name + ".vtp")).string());
  }
  std::vector<Table> all = tables;
  all.insert(all.end(), maps.begin(), maps.end());
  if (output.h5 && !all.empty()) finals.push_back((fs::path(out_dir) / "gauges.h5").string());
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError("gauges: cannot create the output folder '" + out_dir + "': " + ec.message());
  try {
    for (size_t k = 0; k < tables.size(); ++k) write_csv(temp_path(finals[k]), tables[k]);
    for (size_t w = 0; w < maps.size(); ++w) {
      const std::string& csv = finals[tables.size() + 2 * w];
      const std::string& vtp = finals[tables.size() + 2 * w + 1];
      write_csv(temp_path(csv), maps[w]);
      std::vector<std::pair<std::string, std::vector<float>>> fields;
      for (const size_t c : {5, 6, 7, 8}) {
        std::vector<float> v;
        for (const auto& row : maps[w].rows) v.push_back(float(row[c]));
        fields.emplace_back(maps[w].columns[c], std::move(v));
      }
      write_points_vtp(temp_path(vtp), map_points[w], fields,
                       "sekiryu wall pressure map '" + gauges.walls[w].name +
                           "': points on the wall surface (m); peak_pressure_Pa: fluid pressure interpolated at the "
                           "wall, peak_pair_pressure_Pa: pair force / patch area, peak over the snapshots at "
                           "peak_time_s, pair_peak_time_s (s)");
    }
    if (output.h5 && !all.empty()) write_h5(temp_path(finals.back()), all);
    publish(finals);
  } catch (...) {
    discard(finals);
    throw;
  }
  return finals;
}

namespace {

std::string where(const std::string& file, const YAML::Node& n) {
  return file + ":" + std::to_string(n.Mark().line + 1);
}

Vec3d vec3(const YAML::Node& n, const std::string& file, const std::string& key, int dim) {
  if (!n.IsSequence() || (n.size() != 3 && !(dim == 2 && n.size() == 2)))
    throw InputError(where(file, n) + ": " + key + ": expected [x, y, z]" + (dim == 2 ? " or [x, z]" : "") +
                     ", got '" + YAML::Dump(n) + "'");
  double v[3];
  for (size_t i = 0; i < n.size(); ++i) {
    try {
      v[i] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(where(file, n) + ": " + key + "[" + std::to_string(i) + "]: '" + n[i].Scalar() +
                       "' is not a number");
    }
    if (!std::isfinite(v[i])) throw InputError(where(file, n) + ": " + key + ": not finite");
  }
  if (n.size() == 2) return {v[0], 0.0, v[1]};
  return {v[0], v[1], v[2]};
}

}  // namespace

GaugeSet load_gauges(const std::string& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(file + ": scene file not found");
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw InputError(file + ": cannot read the scene file");
  return parse_gauges(text.str(), file);
}

GaugeSet parse_gauges(const std::string& yaml_text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(file + ": " + e.what());
  }
  GaugeSet set;
  const YAML::Node list = root["gauges"];
  if (!list) return set;
  const int dim = root["dimension"] ? root["dimension"].as<int>(3) : 3;
  if (!list.IsSequence()) throw InputError(where(file, list) + ": gauges: expected a list of gauges");
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node g = list[i];
    const std::string at = "gauges[" + std::to_string(i) + "]";
    if (!g.IsMap()) throw InputError(where(file, g) + ": " + at + ": expected a mapping with name and type");
    const std::string type = g["type"] ? g["type"].Scalar() : "";
    const std::string name = g["name"] ? g["name"].Scalar() : "";
    if (name.empty()) throw InputError(where(file, g) + ": " + at + ".name: required");
    const std::string key = at + " '" + name + "'";
    std::set<std::string> allowed = {"name", "type"};
    auto need = [&](const char* k) {
      allowed.insert(k);
      if (!g[k]) throw InputError(where(file, g) + ": " + key + ": '" + k + "' is required for a " + type + " gauge");
      return vec3(g[k], file, key + "." + k, dim);
    };
    auto maybe = [&](const char* k, Vec3d dflt) {
      allowed.insert(k);
      return g[k] ? vec3(g[k], file, key + "." + k, dim) : dflt;
    };
    if (type == "point") {
      const Vec3d x = need("position");
      set.points.push_back({name, x.x, x.y, x.z});
    } else if (type == "wall") {
      set.walls.push_back({name, need("min"), need("max"), need("normal")});
    } else if (type == "section") {
      SectionGauge s;
      s.name = name;
      s.point = need("point");
      s.normal = need("normal");
      s.min = maybe("min", s.min);
      s.max = maybe("max", s.max);
      set.sections.push_back(s);
    } else {
      throw InputError(where(file, g) + ": " + key + ".type: '" + type + "'; valid: point, wall, section");
    }
    for (const auto& kv : g) {
      const std::string k = kv.first.Scalar();
      if (!allowed.count(k)) {
        std::string valid;
        for (const auto& a : allowed) valid += (valid.empty() ? "" : ", ") + a;
        throw InputError(where(file, kv.first) + ": " + key + ": unknown key '" + k + "' for a " + type +
                         " gauge; valid: " + valid);
      }
    }
  }
  try {
    check_names(set);
  } catch (const InputError& e) {
    throw InputError(file + ": " + e.what());
  }
  return set;
}

void check_in_domain(const GaugeSet& set, const Vec3d& lo, const Vec3d& hi, int dim, const std::string& file) {
  auto in = [&](const Vec3d& x) {
    return x.x >= lo.x && x.x <= hi.x && x.z >= lo.z && x.z <= hi.z && (dim == 2 || (x.y >= lo.y && x.y <= hi.y));
  };
  // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "[" + std::string.
  auto str = [](const Vec3d& x) {
    std::string s(1, '[');
    s += num(x.x);
    s += ", ";
    s += num(x.y);
    s += ", ";
    s += num(x.z);
    s += ']';
    return s;
  };
  const std::string dom = "the domain " + str(lo) + " .. " + str(hi);
  for (const auto& g : set.points)
    if (!in({g.x, g.y, g.z}))
      throw InputError(file + ": gauge '" + g.name + "': position " + str({g.x, g.y, g.z}) + " lies outside " + dom);
  for (const auto& g : set.walls) {
    const bool overlap = g.max.x >= lo.x && g.min.x <= hi.x && g.max.z >= lo.z && g.min.z <= hi.z &&
                         (dim == 2 || (g.max.y >= lo.y && g.min.y <= hi.y));
    if (!overlap)
      throw InputError(file + ": gauge '" + g.name + "': box " + str(g.min) + " .. " + str(g.max) + " lies outside " + dom);
  }
  for (const auto& g : set.sections)
    if (!in(g.point))
      throw InputError(file + ": gauge '" + g.name + "': point " + str(g.point) + " lies outside " + dom);
}

RunGauges run_gauges(const std::string& snapshot, const SnapshotMeta& m, const ParticleSet& first) {
  RunGauges g;
  if (const std::optional<GaugeEos> eos = eos_from_meta(m)) {
    // Messages name the scene file the run read: the text is that file's, line for line.
    const std::string name = m.scene_file.empty() ? snapshot + " (run/scene_text)" : m.scene_file;
    g.set = parse_gauges(m.run.scene_text, name);
    if (!g.set.empty()) check_in_domain(g.set, m.run.domain_min, m.run.domain_max, m.dimension, name);
    g.eos = *eos;
    return g;
  }
  if (m.scene_file.empty() || !fs::exists(m.scene_file))
    throw InputError(snapshot + ": the snapshot carries no run constants and the run's scene file '" +
                     m.scene_file + "' is not there: its gauges (and c0) are unknown");
  g.set = load_gauges(m.scene_file);
  if (g.set.empty()) return g;
  const SceneConfig scene = load_scene(m.scene_file);
  const Derived d = derive(scene, first);
  check_in_domain(g.set, d.domain_min, d.domain_max, scene.dimension, m.scene_file);
  g.eos = eos_from_scene(scene, first);
  return g;
}

std::vector<std::string> write_scene_gauges(const std::string& run_dir, const std::string& out_dir) {
  const std::vector<std::string> snaps = snapshots_of(run_dir);
  SnapshotMeta m;
  const ParticleSet p = read_run_snapshot(snaps.front(), &m);
  const RunGauges g = run_gauges(snaps.front(), m, p);
  if (g.set.empty()) return {};
  return write_gauges(run_dir, out_dir, g.set, g.eos, GaugeOutput{true, true});
}

}  // namespace sekiryu::post

// Gauges from snapshots (docs/products.md, "Gauges").
#include "sekiryu/post/gauges.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "sekiryu/sim/scene.h"  // InputError
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu::post {
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Wendland C2 (support 2h), the solver's kernel, in double.
double wendland(double r, double h, int dim) {
  const double q = r / h;
  if (q >= 2.0) return 0.0;
  const double aw = dim == 2 ? 7.0 / (4.0 * kPi * h * h) : 21.0 / (16.0 * kPi * h * h * h);
  const double t = 1.0 - 0.5 * q;
  return aw * t * t * t * t * (2.0 * q + 1.0);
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

double tait_pressure(double rho, double rho0, const GaugeEos& eos) {
  const double b = rho0 * eos.c0 * eos.c0 / eos.gamma;
  return b * (std::pow(rho / rho0, eos.gamma) - 1.0);
}

PointReading evaluate(const PointGauge& g, const ParticleSet& p, const SnapshotMeta& m,
                      const GaugeEos& eos) {
  const int dim = m.dimension;
  const double h = m.h, dp = m.dp, support = 2 * h;
  PointReading out;
  double den = 0, pn = 0;
  Vec3d vn{};
  double top_fluid = -std::numeric_limits<double>::infinity();
  std::vector<double> bed;  // boundary z in the column
  bed.reserve(16);
  for (size_t i = 0; i < p.size(); ++i) {
    const double dx = p.pos[i].x - g.x, dy = dim == 2 ? 0.0 : p.pos[i].y - g.y,
                 dz = p.pos[i].z - g.z;
    const bool fluid = p.kind[i] == uint8_t(Kind::fluid);
    // Column: horizontal distance below dp.
    const double hor2 = dx * dx + dy * dy;
    if (hor2 < dp * dp) {
      if (fluid) top_fluid = std::max(top_fluid, p.pos[i].z);
      else if (is_boundary(p.kind[i])) bed.push_back(p.pos[i].z);
    }
    if (!fluid) continue;
    const double r = std::sqrt(hor2 + dz * dz);
    if (r >= support) continue;
    const double w = wendland(r, h, dim) * m.mass / p.rho[i];
    den += w;
    pn += w * tait_pressure(p.rho[i], m.rho0, eos);
    vn += to_double(p.vel[i]) * w;
    ++out.neighbours;
  }
  if (den > 0) {
    out.pressure = pn / den;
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
  out.mean_pressure = out.particles ? psum / out.particles : 0.0;
  return out;
}

std::vector<std::string> write_gauges(const std::string& run_dir, const std::string& out_dir,
                                      const GaugeSet& gauges, const GaugeEos& eos) {
  check_eos(eos);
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
  const std::vector<std::string> snaps = snapshots_of(run_dir);

  std::vector<std::ostringstream> rows(gauges.points.size() + gauges.walls.size());
  for (size_t k = 0; k < gauges.points.size(); ++k)
    rows[k] << "time_s,pressure_Pa,vx_m_s,vy_m_s,vz_m_s,depth_m,neighbours\n";
  for (size_t k = 0; k < gauges.walls.size(); ++k)
    rows[gauges.points.size() + k] << "time_s,force_N_or_N_per_m,mean_pressure_Pa,particles\n";
  for (const std::string& s : snaps) {
    SnapshotMeta m;
    const ParticleSet p = read_snapshot(s, &m);  // InputError naming the file
    if (!(m.h > 0) || !(m.dp > 0) || !(m.mass > 0) || !(m.rho0 > 0))
      throw InputError(s + ": snapshot metadata lacks h, dp, mass or rho0");
    for (size_t k = 0; k < gauges.points.size(); ++k) {
      const PointReading r = evaluate(gauges.points[k], p, m, eos);
      rows[k] << num(m.time) << ',' << num(r.pressure) << ',' << num(r.velocity.x) << ','
              << num(r.velocity.y) << ',' << num(r.velocity.z) << ',' << num(r.depth) << ','
              << r.neighbours << '\n';
    }
    for (size_t k = 0; k < gauges.walls.size(); ++k) {
      const WallReading r = evaluate(gauges.walls[k], p, m, eos);
      rows[gauges.points.size() + k] << num(m.time) << ',' << num(r.force) << ','
                                     << num(r.mean_pressure) << ',' << r.particles << '\n';
    }
  }

  std::vector<std::string> finals, temps;
  for (const auto& g : gauges.points) finals.push_back((fs::path(out_dir) / ("gauges_" + g.name + ".csv")).string());
  for (const auto& g : gauges.walls) finals.push_back((fs::path(out_dir) / ("gauges_" + g.name + ".csv")).string());
  auto cleanup = [&] {
    std::error_code ec;
    for (const auto& t : temps) fs::remove(t, ec);
  };
  fs::create_directories(out_dir);
  for (size_t k = 0; k < finals.size(); ++k) {
    const std::string tmp = finals[k] + ".tmp";
    temps.push_back(tmp);
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << rows[k].str();
    f.close();
    if (!f) {
      cleanup();
      throw std::runtime_error("gauges: cannot write '" + tmp + "'");
    }
  }
  for (size_t k = 0; k < finals.size(); ++k) {
    std::error_code ec;
    fs::rename(temps[k], finals[k], ec);
    if (ec) {
      cleanup();
      throw std::runtime_error("gauges: cannot rename '" + temps[k] + "' to '" + finals[k] + "': " + ec.message());
    }
  }
  return finals;
}

}  // namespace sekiryu::post

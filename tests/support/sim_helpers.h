#pragma once
// Shared measuring helpers for the validation tests: run to a time, interpolate a field,
// locate a front. They read particles through the public API only.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sekiryu/sim/engine.h"
#include "sph/eos.h"
#include "sph/kernels.h"

namespace sekiryu::test {

// An empty folder under the temporary directory for one device instance's run.
inline std::string fresh_run_dir(const std::string& name, Device dev) {
  const auto d = std::filesystem::temp_directory_path() / (name + "_" + device_name(dev));
  std::filesystem::remove_all(d);
  return d.string();
}

// A run folder's snapshots (RUN/snapshots/snap_NNNN.h5), in order.
inline std::vector<std::string> snapshot_files(const std::string& run_dir) {
  std::vector<std::string> s;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(run_dir) / "snapshots")) s.push_back(e.path().string());
  std::sort(s.begin(), s.end());
  return s;
}

inline void run_until(Engine& e, double t) {
  while (e.time() < t - 1e-12) e.step();
}

inline ParticleSet snapshot(const Engine& e) {
  ParticleSet p;
  e.download(p);
  return p;
}

// Shepard-normalised SPH interpolation of the Tait pressure of fluid particles at x.
inline double probe_pressure(const ParticleSet& p, const Engine& e, const SceneConfig& s, Vec3d x) {
  const Derived& d = e.derived();
  const auto k = sph::WendlandC2::make(float(d.h), s.dimension);
  const auto eos = sph::Tait::make(float(s.eos.rho0), float(d.c0), float(s.eos.gamma));
  double num = 0, den = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != uint8_t(Kind::fluid)) continue;
    const Vec3d r = p.pos[i] - x;
    const double dist = std::sqrt(norm2(r));
    if (dist >= 2 * d.h) continue;
    const double w = k.w(float(dist)) * d.mass / p.rho[i];
    num += w * eos.pressure(p.rho[i]);
    den += w;
  }
  return den > 0 ? num / den : 0.0;
}

inline double kinetic_energy(const ParticleSet& p, double mass) {
  double ke = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == uint8_t(Kind::fluid)) ke += 0.5 * mass * norm2(to_double(p.vel[i]));
  return ke;
}

// Reads "x,y" rows of a reference CSV (comment lines start with '#', one header row).
inline std::vector<std::pair<double, double>> read_csv2(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::pair<double, double>> rows;
  std::string line;
  bool header = true;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) { header = false; continue; }
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream is(line);
    double a, b;
    if (is >> a >> b) rows.emplace_back(a, b);
  }
  return rows;
}

// Linear interpolation in a table sorted by the first column.
inline double interp(const std::vector<std::pair<double, double>>& t, double x) {
  for (size_t i = 1; i < t.size(); ++i)
    if (x <= t[i].first) {
      const double u = (x - t[i - 1].first) / (t[i].first - t[i - 1].first);
      return t[i - 1].second + u * (t[i].second - t[i - 1].second);
    }
  return t.back().second;
}

// The still-water tank of the hydrostatic validation (2-D, 0.6 m wide, 0.3 m of water,
// dp 0.015 m, 3 DBC layers), shared by the tests that need settled water.
inline SceneConfig hydrostatic_tank_scene(IntegratorKind integ) {
  SceneConfig s;
  s.file = "<hydrostatic tank>";
  s.name = "hydrostatic";
  s.dimension = 2;
  s.dp = 0.015;
  s.t_end = 1e9;
  s.integrator.kind = integ;
  s.eos.zeta = 20;
  s.viscosity.alpha = 0.02;
  FluidBox f;
  f.min = {0, 0, 0};
  f.max = {0.6, 0, 0.3};
  s.fluid.push_back(f);
  BoundaryBox b;
  b.min = {0, 0, 0};
  b.max = {0.6, 0, 0.45};
  b.faces.zmax = false;
  b.layers = 3;
  s.boundaries.push_back(b);
  return s;
}

// The granular collapse's channel: a solid floor two spacings thick (top at z = 0) from the wall
// to x = len, and a solid wall (face at x = 0) of height h.
inline void add_floor_and_wall(SceneConfig& s, double dp, double len, double h) {
  BoundaryBox floor;
  floor.min = {-2 * dp, 0, -2 * dp};
  floor.max = {len, 0, 0};
  floor.fill = BoxFill::solid;
  s.boundaries.push_back(floor);
  BoundaryBox wall;
  wall.min = {-2 * dp, 0, 0};
  wall.max = {0, 0, h};
  wall.fill = BoxFill::solid;
  s.boundaries.push_back(wall);
}

// Sanitizer builds (SEKIRYU_SANITIZE, the asan preset) define SEKIRYU_TEST_QUICK: fewer steps where
// a test says so. A property of the build, not a knob.
constexpr bool quick() {
#ifdef SEKIRYU_TEST_QUICK
  return true;
#else
  return false;
#endif
}

}  // namespace sekiryu::test

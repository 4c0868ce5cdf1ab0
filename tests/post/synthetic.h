#pragma once
// Synthetic snapshots shared by the post-processing tests: a temporary folder, particles on a
// dp lattice, and a 0.5 m slab of fluid on a plane (boundary particles in 2 layers under z = 0).
#include <cmath>
#include <filesystem>
#include <functional>
#include <random>
#include <string>

#include "sekiryu/sim/particles.h"

namespace sekiryu::post {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("sekiryu_post_" + name + "_" + std::to_string(std::random_device{}()))) {
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

inline void add(ParticleSet& p, Vec3d x, Kind k, Vec3f v = {0, 0, 0}, uint8_t material = 0) {
  p.pos.push_back(x);
  p.vel.push_back(v);
  p.rho.push_back(1000.0f);
  p.id.push_back(uint32_t(p.id.size()));
  p.kind.push_back(uint8_t(k));
  p.group.push_back(0);
  p.material.push_back(material);
}

inline SnapshotMeta meta_for(double dp, double t, const std::string& scene_file = "") {
  SnapshotMeta m;
  m.time = t;
  m.dp = dp;
  m.h = 2 * dp;
  m.rho0 = 1000;
  m.mass = 1000 * dp * dp * dp;
  m.dimension = 3;
  m.scene = "slab";
  m.scene_file = scene_file;
  return m;
}

// Densities of a fluid at rest under gravity g with its free surface at z = surface(x, y): the
// inverse Tait EOS of p = rho0 g (surface - z), p = B((rho/rho0)^gamma - 1), B = rho0 c0^2/gamma.
inline void make_hydrostatic(ParticleSet& p, const std::function<double(double, double)>& surface, double c0,
                             double rho0 = 1000, double gamma = 7, double g = 9.81) {
  const double b = rho0 * c0 * c0 / gamma;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != uint8_t(Kind::fluid)) continue;
    const double pr = rho0 * g * (surface(p.pos[i].x, p.pos[i].y) - p.pos[i].z);
    p.rho[i] = float(rho0 * std::pow(1.0 + pr / b, 1.0 / gamma));
  }
}

// Plane z = 0 over [ox, ox + lx] x [oy, oy + ly], a slab of thickness t over the fluid box.
struct Plane {
  double dp = 0.05, ox = 0, oy = 0, lx = 3, ly = 2;
  double fx0 = 0.5, fx1 = 2.5, fy0 = 0.5, fy1 = 1.5, thick = 0.5;
  ParticleSet make(bool fluid = true, Vec3f v = {0, 0, 0}, double thickness = -1) const {
    ParticleSet p;
    const int nx = int(std::lround(lx / dp)), ny = int(std::lround(ly / dp));
    const int nz = int(std::lround((thickness < 0 ? thick : thickness) / dp));
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double x = ox + (i + 0.5) * dp, y = oy + (j + 0.5) * dp;
        for (int k = 0; k < 2; ++k) add(p, {x, y, -(k + 0.5) * dp}, Kind::boundary_fixed);
        if (!fluid || x < ox + fx0 || x > ox + fx1 || y < oy + fy0 || y > oy + fy1) continue;
        for (int k = 0; k < nz; ++k) add(p, {x, y, (k + 0.5) * dp}, Kind::fluid, v);
      }
    return p;
  }
  double footprint() const { return (fx1 - fx0) * (fy1 - fy0); }
};

}  // namespace sekiryu::post

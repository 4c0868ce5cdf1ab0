// Particles on one global lattice (spacing dp, anchored at the origin) so that boxes written
// independently line up; where a fluid point coincides with a boundary point the boundary wins,
// and where boundary boxes overlap the earlier one does.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "../engine/factory.h"
#include "sph/eos.h"
#include "sekiryu/sim/engine.h"
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu {
namespace {

struct IndexBox {
  int64_t lo[3], hi[3];
};

IndexBox lattice_range(const Vec3d& mn, const Vec3d& mx, double dp, int dim) {
  IndexBox b{};
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = int64_t(std::ceil(component(mn, a) / dp - 1e-6));
    b.hi[a] = int64_t(std::floor(component(mx, a) / dp + 1e-6));
  }
  if (dim == 2) b.lo[1] = b.hi[1] = 0;
  return b;
}

// The lattice points a boundary box owns, as a predicate: generation and the "boundary wins"
// test share it, so no hash set of points is needed (scenes reach 10^8-10^9 particles).
struct BoundaryShape {
  IndexBox outer;  // grown outward across the drawn faces
  IndexBox inner;  // the box itself
  bool solid;
  bool lo_on[3], hi_on[3];
  bool contains(int64_t i, int64_t j, int64_t k) const {
    const int64_t q[3] = {i, j, k};
    for (int a = 0; a < 3; ++a)
      if (q[a] < outer.lo[a] || q[a] > outer.hi[a]) return false;
    if (solid) return true;
    for (int a = 0; a < 3; ++a)
      if ((lo_on[a] && q[a] <= inner.lo[a]) || (hi_on[a] && q[a] >= inner.hi[a])) return true;
    return false;
  }
};

BoundaryShape shape_of(const BoundaryBox& bb, double dp, int dim) {
  BoundaryShape s{};
  s.inner = lattice_range(bb.min, bb.max, dp, dim);
  s.outer = s.inner;
  s.solid = bb.fill == BoxFill::solid;
  const bool lo[3] = {bb.faces.xmin, dim == 3 && bb.faces.ymin, bb.faces.zmin};
  const bool hi[3] = {bb.faces.xmax, dim == 3 && bb.faces.ymax, bb.faces.zmax};
  for (int a = 0; a < 3; ++a) {
    s.lo_on[a] = lo[a];
    s.hi_on[a] = hi[a];
    if (!s.solid && lo[a]) s.outer.lo[a] -= bb.layers - 1;
    if (!s.solid && hi[a]) s.outer.hi[a] += bb.layers - 1;
  }
  return s;
}

// Lattice points per axis of [mn, mx], in double: a dp typo gives counts far past int64.
double lattice_points(double mn, double mx, double dp) {
  return std::max(0.0, std::floor(mx / dp + 1e-6) - std::ceil(mn / dp - 1e-6) + 1);
}

// An upper bound of what build_particles makes (exact for boxes that do not overlap), from the
// boxes' extents alone, so that a scene over the limit is refused before anything is counted.
void check_particle_count(const SceneConfig& s, size_t max_particles) {
  const double dp = s.dp;
  const int dim = s.dimension;
  double total = 0, largest = -1;
  std::string largest_what;
  auto account = [&](double n, const std::string& what) {
    total += n;
    if (n > largest) {
      largest = n;
      largest_what = what;
    }
  };
  for (size_t b = 0; b < s.fluid.size(); ++b) {
    const FluidBox& fb = s.fluid[b];
    double n = 1;
    for (int a = 0; a < 3; ++a)
      if (!(dim == 2 && a == 1)) n *= lattice_points(component(fb.min, a), component(fb.max, a), dp);
    account(n, "fluid[" + std::to_string(b) + "]" + (fb.line.empty() ? "" : " at " + fb.line));
  }
  for (size_t b = 0; b < s.boundaries.size(); ++b) {
    const BoundaryBox& bb = s.boundaries[b];
    const bool lo[3] = {bb.faces.xmin, dim == 3 && bb.faces.ymin, bb.faces.zmin};
    const bool hi[3] = {bb.faces.xmax, dim == 3 && bb.faces.ymax, bb.faces.zmax};
    double outer = 1, hollow = 1;  // a surface box is its grown box less the inside no face layer reaches
    for (int a = 0; a < 3; ++a) {
      if (dim == 2 && a == 1) continue;
      const double n = lattice_points(component(bb.min, a), component(bb.max, a), dp);
      const double grown = bb.fill == BoxFill::solid ? n : n + (lo[a] ? bb.layers - 1 : 0) + (hi[a] ? bb.layers - 1 : 0);
      outer *= grown;
      hollow *= std::max(0.0, grown - (lo[a] ? double(bb.layers) : 0.0) - (hi[a] ? double(bb.layers) : 0.0));
    }
    account(bb.fill == BoxFill::solid ? outer : outer - hollow, "boundaries[" + std::to_string(b) + "]" + (bb.line.empty() ? "" : " at " + bb.line));
  }
  const double limit = std::min(double(max_particles), double(UINT32_MAX));
  if (!(total <= limit)) {
    char b[256];
    std::snprintf(b, sizeof b,
                  "dp = %g m gives %.4g particles (%s holds the most, %.4g), about %.3g GiB at %g bytes/particle, more "
                  "than the limit of %.0f",
                  dp, total, largest_what.c_str(), largest, total * kBytesPerParticle / (1024.0 * 1024.0 * 1024.0),
                  kBytesPerParticle, limit);
    throw InputError(s.file + ": " + b + "; raise dp or the limit (sekiryu run --max-particles" +
                     (limit < double(max_particles) ? ", at most 2^32" : "") + ")");
  }
}

template <class F>
void for_box(const IndexBox& b, F&& f) {
  for (int64_t k = b.lo[2]; k <= b.hi[2]; ++k)
    for (int64_t j = b.lo[1]; j <= b.hi[1]; ++j)
      for (int64_t i = b.lo[0]; i <= b.hi[0]; ++i) f(i, j, k);
}

}  // namespace

ParticleSet build_particles(const SceneConfig& s, size_t max_particles) {
  if (!s.particles_file.empty()) {  // prepared by `sekiryu prepare` (libterrain)
    SnapshotMeta m;
    ParticleSet p = read_snapshot(s.particles_file, &m);
    if (std::abs(m.dp - s.dp) > 1e-9 * s.dp)
      throw InputError(s.particles_file + ": particles were made at dp = " + std::to_string(m.dp) +
                       " m but the scene " + s.file + " says dp = " + std::to_string(s.dp) + " m");
    for (size_t i = 0; i < p.size(); ++i)
      if (p.id[i] != i) throw InputError(s.particles_file + ": dataset id is not 0..N-1 in order");
    const size_t nmat = std::max<size_t>(1, s.materials.size());
    for (size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] > uint8_t(Kind::bed))
        throw InputError(s.particles_file + ": dataset kind: particle " + std::to_string(i) + " has kind " +
                         std::to_string(int(p.kind[i])) + " (valid: 0 fluid, 1 fixed, 2 moving, 3 bed)");
      if (p.material[i] >= nmat)
        throw InputError(s.particles_file + ": dataset material: particle " + std::to_string(i) +
                         " has material " + std::to_string(int(p.material[i])) + " but the scene " + s.file +
                         " defines " + std::to_string(s.materials.size()) + " materials");
      if (p.kind[i] == uint8_t(Kind::bed) && (s.materials.empty() || !s.materials[p.material[i]].erodible))
        throw InputError(s.particles_file + ": particle " + std::to_string(i) +
                         " is a bed particle (kind 3) but its material is not erodible in " + s.file);
    }
    if (s.inlets.empty() && p.count(Kind::fluid) + p.count(Kind::bed) == 0)
      throw InputError(s.particles_file + ": holds no fluid particle (and the scene has no inlet to feed one)");
    return p;
  }
  check_particle_count(s, max_particles);
  const double dp = s.dp;
  const int dim = s.dimension;
  ParticleSet p;
  size_t count = 0;
  bool counting = true;  // pass 1 counts, pass 2 fills: no vector growth at 10^8+ particles
  std::vector<BoundaryShape> shapes;
  for (const BoundaryBox& bb : s.boundaries) shapes.push_back(shape_of(bb, dp, dim));
  auto owned_before = [&](size_t nshapes, int64_t i, int64_t j, int64_t k) {
    for (size_t b = 0; b < nshapes; ++b)
      if (shapes[b].contains(i, j, k)) return true;
    return false;
  };
  auto add = [&](int64_t i, int64_t j, int64_t k, Kind kind, uint8_t group) {
    if (!counting) {
      p.pos[count] = {double(i) * dp, double(j) * dp, double(k) * dp};
      p.vel[count] = {0, 0, 0};
      p.rho[count] = float(s.eos.rho0);
      p.id[count] = uint32_t(count);
      p.kind[count] = uint8_t(kind);
      p.group[count] = group;
      p.material[count] = 0;
    }
    ++count;
  };
  std::vector<std::pair<size_t, size_t>> ranges;  // per fluid box, [first, last)
  for (int pass = 0; pass < 2; ++pass) {
  counting = pass == 0;
  if (!counting) {
    if (count > size_t(UINT32_MAX)) throw InputError(s.file + ": more than 2^32 particles at dp = " + std::to_string(dp) + " m");
    p.resize(count);
    count = 0;
  }
  ranges.clear();

  for (size_t b = 0; b < s.boundaries.size(); ++b) {
    const BoundaryBox& bb = s.boundaries[b];
    uint8_t group = 0;
    Kind kind = Kind::boundary_fixed;
    if (!bb.motion.empty()) {
      for (size_t m = 0; m < s.motions.size(); ++m)
        if (s.motions[m].name == bb.motion) group = uint8_t(m);
      kind = Kind::boundary_moving;
    }
    for_box(shapes[b].outer, [&](int64_t i, int64_t j, int64_t k) {
      if (shapes[b].contains(i, j, k) && !owned_before(b, i, j, k)) add(i, j, k, kind, group);
    });
  }

  // Fluid: first positions, then the hydrostatic density once c0 is known.
  std::vector<IndexBox> fluid_boxes;
  for (const FluidBox& fb : s.fluid) {
    const size_t first = count;
    const IndexBox fbox = lattice_range(fb.min, fb.max, dp, dim);
    for_box(fbox, [&](int64_t i, int64_t j, int64_t k) {
      if (owned_before(shapes.size(), i, j, k)) return;
      for (const IndexBox& o : fluid_boxes)  // overlapping fluid boxes: the first one wins
        if (i >= o.lo[0] && i <= o.hi[0] && j >= o.lo[1] && j <= o.hi[1] && k >= o.lo[2] && k <= o.hi[2]) return;
      add(i, j, k, Kind::fluid, 0);
    });
    fluid_boxes.push_back(fbox);
    ranges.emplace_back(first, count);
  }
  }  // passes
  double fz_lo = 1e300, fz_hi = -1e300;
  for (size_t b = 0; b < s.fluid.size(); ++b)
    for (size_t n = ranges[b].first; n < ranges[b].second; ++n) {
      p.vel[n] = to_float(s.fluid[b].velocity);
      p.material[n] = uint8_t(s.fluid[b].material_index);
      if (s.rheology_enabled() && s.materials[size_t(s.fluid[b].material_index)].erodible) {
        p.kind[n] = uint8_t(Kind::bed);
        continue;
      }
      // The fluid's extent only, as the engine derives c0 (engine_factory.cpp): a density
      // written at another c0 reads back as another pressure (with a bed as deep as the water
      // under it, half the hydrostatic one).
      fz_lo = std::min(fz_lo, p.pos[n].z);
      fz_hi = std::max(fz_hi, p.pos[n].z);
    }
  if (!s.fluid.empty() && p.count(Kind::fluid) + p.count(Kind::bed) == 0)
    throw InputError(s.file + ": the fluid boxes hold no lattice point at dp = " + std::to_string(dp) +
                     " m (or all coincide with boundary points)");
  const double c0 = sound_speed(s, fz_lo, fz_hi);
  const double gz = -s.gravity.z;
  // Vertical extent of each box's particles (half a spacing beyond the outer rows), so that a
  // box under another (a bed under a source, water over a bed) starts with the overburden.
  std::vector<double> top(s.fluid.size(), -1e300), bottom(s.fluid.size(), 1e300);
  for (size_t b = 0; b < s.fluid.size(); ++b) {
    for (size_t n = ranges[b].first; n < ranges[b].second; ++n) {
      top[b] = std::max(top[b], p.pos[n].z + 0.5 * dp);
      bottom[b] = std::min(bottom[b], p.pos[n].z - 0.5 * dp);
    }
  }
  auto rho0_of = [&](size_t b) {
    return s.rheology_enabled() ? s.materials[size_t(s.fluid[b].material_index)].rho0 : s.eos.rho0;
  };
  for (size_t b = 0; b < s.fluid.size(); ++b) {
    const double rho0 = rho0_of(b);
    const sph::Tait eos = sph::Tait::make(float(rho0), float(c0), float(s.eos.gamma));
    for (size_t n = ranges[b].first; n < ranges[b].second; ++n) p.rho[n] = float(rho0);
    if (!s.fluid[b].hydrostatic || gz <= 0 || ranges[b].first == ranges[b].second) continue;
    for (size_t n = ranges[b].first; n < ranges[b].second; ++n) {
      double pr = rho0 * gz * (top[b] - p.pos[n].z);
      for (size_t o = 0; o < s.fluid.size(); ++o) {
        const FluidBox& ob = s.fluid[o];
        const bool above = o != b && bottom[o] >= top[b] - 1e-9 * dp && ranges[o].first != ranges[o].second;
        const bool over = p.pos[n].x >= ob.min.x - 0.5 * dp && p.pos[n].x <= ob.max.x + 0.5 * dp &&
                          (dim == 2 || (p.pos[n].y >= ob.min.y - 0.5 * dp && p.pos[n].y <= ob.max.y + 0.5 * dp));
        if (above && over) pr += rho0_of(o) * gz * (top[o] - bottom[o]);
      }
      p.rho[n] = float(eos.density(pr));
    }
  }
  return p;
}

}  // namespace sekiryu

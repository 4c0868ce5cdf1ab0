// Particles on one global lattice (spacing dp, anchored at the origin) so that boxes written
// independently line up; where a fluid point coincides with a boundary point the boundary wins.
#include <cmath>
#include <cstdint>
#include <unordered_set>

#include "../engine/factory.h"
#include "../../physics/sph/eos.h"
#include "sekiryu/sim/engine.h"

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

uint64_t pack(int64_t i, int64_t j, int64_t k) {
  constexpr int64_t off = int64_t(1) << 20;
  return (uint64_t(i + off) << 42) | (uint64_t(j + off) << 21) | uint64_t(k + off);
}

template <class F>
void for_box(const IndexBox& b, F&& f) {
  for (int64_t k = b.lo[2]; k <= b.hi[2]; ++k)
    for (int64_t j = b.lo[1]; j <= b.hi[1]; ++j)
      for (int64_t i = b.lo[0]; i <= b.hi[0]; ++i) f(i, j, k);
}

}  // namespace

ParticleSet build_particles(const SceneConfig& s) {
  const double dp = s.dp;
  const int dim = s.dimension;
  ParticleSet p;
  std::unordered_set<uint64_t> taken;
  auto add = [&](int64_t i, int64_t j, int64_t k, Kind kind, uint8_t group) {
    if (!taken.insert(pack(i, j, k)).second) return false;
    p.pos.push_back({double(i) * dp, double(j) * dp, double(k) * dp});
    p.vel.push_back({0, 0, 0});
    p.rho.push_back(float(s.eos.rho0));
    p.id.push_back(uint32_t(p.id.size()));
    p.kind.push_back(uint8_t(kind));
    p.group.push_back(group);
    return true;
  };

  for (const BoundaryBox& bb : s.boundaries) {
    uint8_t group = 0;
    Kind kind = Kind::boundary_fixed;
    if (!bb.motion.empty()) {
      for (size_t m = 0; m < s.motions.size(); ++m)
        if (s.motions[m].name == bb.motion) group = uint8_t(m);
      kind = Kind::boundary_moving;
    }
    const IndexBox b = lattice_range(bb.min, bb.max, dp, dim);
    if (bb.fill == BoxFill::solid) {
      for_box(b, [&](int64_t i, int64_t j, int64_t k) { add(i, j, k, kind, group); });
      continue;
    }
    const bool lo_on[3] = {bb.faces.xmin, dim == 3 && bb.faces.ymin, bb.faces.zmin};
    const bool hi_on[3] = {bb.faces.xmax, dim == 3 && bb.faces.ymax, bb.faces.zmax};
    const int64_t extra = bb.layers - 1;
    IndexBox e = b;  // grown outward across every drawn face
    for (int a = 0; a < 3; ++a) {
      if (lo_on[a]) e.lo[a] -= extra;
      if (hi_on[a]) e.hi[a] += extra;
    }
    for_box(e, [&](int64_t i, int64_t j, int64_t k) {
      const int64_t q[3] = {i, j, k};
      bool on = false;
      for (int a = 0; a < 3; ++a) on |= (lo_on[a] && q[a] <= b.lo[a]) || (hi_on[a] && q[a] >= b.hi[a]);
      if (on) add(i, j, k, kind, group);
    });
  }

  // Fluid: first positions, then the hydrostatic density once c0 is known.
  std::vector<std::pair<size_t, size_t>> ranges;  // per fluid box, [first, last)
  double fz_lo = 1e300, fz_hi = -1e300;
  for (const FluidBox& fb : s.fluid) {
    const size_t first = p.size();
    for_box(lattice_range(fb.min, fb.max, dp, dim),
            [&](int64_t i, int64_t j, int64_t k) { add(i, j, k, Kind::fluid, 0); });
    for (size_t n = first; n < p.size(); ++n) {
      p.vel[n] = to_float(fb.velocity);
      fz_lo = std::min(fz_lo, p.pos[n].z);
      fz_hi = std::max(fz_hi, p.pos[n].z);
    }
    ranges.emplace_back(first, p.size());
  }
  if (p.count(Kind::fluid) == 0)
    throw InputError(s.file + ": the fluid boxes hold no lattice point at dp = " + std::to_string(dp) +
                     " m (or all coincide with boundary points)");
  const double c0 = sound_speed(s, fz_lo, fz_hi);
  const sph::Tait eos = sph::Tait::make(float(s.eos.rho0), float(c0), float(s.eos.gamma));
  const double gz = -s.gravity.z;
  for (size_t b = 0; b < s.fluid.size(); ++b) {
    if (!s.fluid[b].hydrostatic || gz <= 0) continue;
    double top = -1e300;
    for (size_t n = ranges[b].first; n < ranges[b].second; ++n) top = std::max(top, p.pos[n].z);
    top += 0.5 * dp;  // the free surface lies half a spacing above the top particles
    for (size_t n = ranges[b].first; n < ranges[b].second; ++n)
      p.rho[n] = float(eos.density(s.eos.rho0 * gz * (top - p.pos[n].z)));
  }
  return p;
}

}  // namespace sekiryu

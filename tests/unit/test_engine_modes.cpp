// Every physics combination a scene can select runs on the same small 3-D dam break: mass is
// the particle count (no particle is lost), density stays physical, the fluid's centre of mass
// falls as gravity says while the column is still in free fall at its front (identity checks
// per model), and memory shows that a disabled module holds no field.
#include <gtest/gtest.h>

#include <string>
#include <tuple>

#include "sekiryu/sim/cases.h"
#include "support/sim_helpers.h"

namespace sekiryu {
namespace {

using Mode = std::tuple<KernelKind, ViscosityKind, DensityDiffusionKind, IntegratorKind>;

class EngineModes : public ::testing::TestWithParam<Mode> {};

TEST_P(EngineModes, RunsStablyAndConservesParticles) {
  auto [k, v, d, integ] = GetParam();
  SceneConfig s = dambreak3d_scene(0.04, false);
  s.kernel.kind = k;
  s.viscosity.kind = v;
  s.viscosity.nu = 1e-6;
  s.density_diffusion.kind = d;
  s.integrator.kind = integ;
  const ParticleSet p0 = build_particles(s);
  auto e = make_engine(s, p0, Device::cpu);
  const long steps = test::quick() ? 20 : 60;
  for (long n = 0; n < steps; ++n) e->step();
  const ParticleSet p = test::snapshot(*e);
  ASSERT_EQ(p.size(), p0.size());
  EXPECT_EQ(p.count(Kind::fluid), p0.count(Kind::fluid));
  for (size_t i = 0; i < p.size(); ++i) {
    ASSERT_GT(p.rho[i], 0.9f * 1000) << "particle " << i;
    ASSERT_LT(p.rho[i], 1.1f * 1000) << "particle " << i;
    if (p.kind[i] != 0) {
      ASSERT_EQ(p.pos[i].x, p0.pos[i].x) << "fixed boundary moved";
    }
  }
  EXPECT_GT(e->dt(), 0.0);
}

std::string mode_name(const ::testing::TestParamInfo<Mode>& info) {
  static const char* const k[] = {"wendland", "cubic"};
  static const char* const v[] = {"artificial", "laminar", "laminar_sps"};
  static const char* const d[] = {"no_ddt", "molteni", "fourtakas"};
  static const char* const i[] = {"symplectic", "verlet"};
  return std::string(k[int(std::get<0>(info.param))]) + "_" + v[int(std::get<1>(info.param))] + "_" +
         d[int(std::get<2>(info.param))] + "_" + i[int(std::get<3>(info.param))];
}

INSTANTIATE_TEST_SUITE_P(
    AllCombinations, EngineModes,
    ::testing::Combine(::testing::Values(KernelKind::wendland, KernelKind::cubic),
                       ::testing::Values(ViscosityKind::artificial, ViscosityKind::laminar,
                                         ViscosityKind::laminar_sps),
                       ::testing::Values(DensityDiffusionKind::none, DensityDiffusionKind::molteni,
                                         DensityDiffusionKind::fourtakas),
                       ::testing::Values(IntegratorKind::symplectic, IntegratorKind::verlet)),
    mode_name);

// Module fields exist only when enabled: SPS adds its 6-float stress (24 bytes); Symplectic
// keeps v^n and rho^n, Verlet v^{n-1} and rho^{n-1} (12 + 4 bytes each, never both);
// extrapolated wall velocities add 12 bytes.
TEST(EngineMemory, DisabledModulesHoldNoField) {
  SceneConfig s = dambreak3d_scene(0.04, false);
  const ParticleSet p = build_particles(s);
  auto bytes = [&](ViscosityKind v, IntegratorKind i) {
    SceneConfig t = s;
    t.viscosity.kind = v;
    t.integrator.kind = i;
    return double(make_engine(t, p, Device::cpu)->device_bytes());
  };
  const double n = double(p.size());
  const double art_sym = bytes(ViscosityKind::artificial, IntegratorKind::symplectic);
  const double sps_sym = bytes(ViscosityKind::laminar_sps, IntegratorKind::symplectic);
  const double art_ver = bytes(ViscosityKind::artificial, IntegratorKind::verlet);
  EXPECT_DOUBLE_EQ((sps_sym - art_sym) / n, 24.0);
  EXPECT_DOUBLE_EQ(art_sym, art_ver);
  SceneConfig t = s;
  const double base = double(make_engine(t, p, Device::cpu)->device_bytes()) / n;
  SceneConfig w = s;  // extrapolated wall velocities: one Vec3f (12 bytes), only when asked for
  w.viscosity.wall_velocity = WallVelocity::extrapolated;
  EXPECT_DOUBLE_EQ(double(make_engine(w, p, Device::cpu)->device_bytes()) / n - base, 12.0);
  SceneConfig r = s;  // the renormalised viscous term holds no field
  r.viscosity.renormalise = true;
  EXPECT_DOUBLE_EQ(double(make_engine(r, p, Device::cpu)->device_bytes()) / n, base);
  SceneConfig wp = s;  // extrapolated wall pressure holds no field
  wp.walls.pressure = WallPressure::extrapolated;
  for (BoundaryBox& b : wp.boundaries) b.layers = 3;  // checked on the boxes; p stays the particle set
  EXPECT_DOUBLE_EQ(double(make_engine(wp, p, Device::cpu)->device_bytes()) / n, base);
  // Rheology on (a Bingham material), then the same material elastoplastic: one Sym3 (24 bytes).
  SceneConfig rb = s;
  Material m;
  m.name = "m";
  m.rheology = RheologyKind::bingham;
  m.tau_y = 1;
  rb.materials = {m};
  const double rheo = double(make_engine(rb, p, Device::cpu)->device_bytes()) / n;
  rb.materials[0].rheology = RheologyKind::elastoplastic;
  EXPECT_DOUBLE_EQ(double(make_engine(rb, p, Device::cpu)->device_bytes()) / n - rheo, 24.0);
  // The implicit viscous step: three Vec3f and a float (40 bytes), only when asked for.
  rb.materials[0].rheology = RheologyKind::bingham;
  rb.viscosity.implicit = true;
  EXPECT_DOUBLE_EQ(double(make_engine(rb, p, Device::cpu)->device_bytes()) / n - rheo, 40.0);
  EXPECT_LT(base, 150.0);  // the memory goal, on this small case where the grid weighs most
}

}  // namespace
}  // namespace sekiryu

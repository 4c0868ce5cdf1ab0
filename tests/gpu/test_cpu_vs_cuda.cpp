// CPU and CUDA run the same passes: on the 3-D dam break (dp = 0.02 m) they must give the same
// particle count and a front position within 1% at t = 0.5 s. The largest per-particle
// difference is reported (the flow is chaotic, so it is a figure, not an assertion).
// Skips, saying so, where no CUDA device is visible (CI).
//
// `gpu_tests --cpu-reference=<dir>` splits a test across two machines: where <dir> lacks the test's
// CPU snapshots (t = 0.05 and 0.5 s), the CPU half runs and writes them there (then, without a GPU,
// the test skips); where they exist, only the CUDA half runs and is compared with them. The long
// CPU halves then run on a workstation, and a short GPU lease suffices (scripts/device.sh run gpuref).
//
// Pass level: CpuVsCuda.RandomParticlesOneStep compares one step from the same random state,
// particle by particle (accelerations and drho/dt), so that a pass that differs between the
// backends shows without a chaotic flow in between.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "sekiryu/sim/cases.h"
#include "sekiryu/sim/snapshot_io.h"
#include "support/sim_helpers.h"
#include "support/test_flags.h"

namespace sekiryu {
namespace {

struct Front {
  double front, mean_x;
};
Front measure(const ParticleSet& p) {
  Front f{0, 0};
  size_t n = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == 0) { f.front = std::max(f.front, p.pos[i].x); f.mean_x += p.pos[i].x; ++n; }
  f.mean_x /= double(n);
  return f;
}

// Deposited particles are held at exactly zero velocity (RestPass), so a zero speed counts them.
size_t at_rest(const ParticleSet& p) {
  size_t n = 0;
  for (size_t i = 0; i < p.size(); ++i) n += (p.kind[i] == 0 && norm2(p.vel[i]) == 0.0);
  return n;
}

size_t entrained(const ParticleSet& p) {
  size_t n = 0;
  for (size_t i = 0; i < p.size(); ++i) n += (p.kind[i] == 0 && p.material[i] == 1);
  return n;
}

// The CPU half: run live, or read from (or written to) --cpu-reference.
struct CpuHalf {
  ParticleSet early, late;
  double time = 0;
  long steps = 0;
};

// "<dir>/<test name>" under --cpu-reference=<dir>; empty without the flag.
std::string reference_base() {
  const std::string& dir = test::flags().cpu_reference;
  if (dir.empty()) return "";
  return dir + "/" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
}

CpuHalf cpu_half(const SceneConfig& s, const ParticleSet& p0, const std::string& base) {
  CpuHalf c;
  if (!base.empty() && std::filesystem::exists(base + "_t0.50.h5")) {
    SnapshotMeta m;
    c.early = read_snapshot(base + "_t0.05.h5");
    c.late = read_snapshot(base + "_t0.50.h5", &m);
    // A reference from another scene (or an older build of it) must not pass for this one.
    EXPECT_EQ(c.late.size(), p0.size()) << base << ": particle count differs from this scene's";
    EXPECT_EQ(m.dp, s.dp) << base << ": dp differs from this scene's";
    c.time = m.time;
    c.steps = m.step;
    std::printf("  CPU half read from %s_t0.{05,50}.h5\n", base.c_str());
    return c;
  }
  auto cpu = make_engine(s, p0, Device::cpu);
  test::run_until(*cpu, 0.05);
  c.early = test::snapshot(*cpu);
  test::run_until(*cpu, 0.5);
  c.late = test::snapshot(*cpu);
  c.time = cpu->time();
  c.steps = cpu->steps();
  if (!base.empty()) {
    std::filesystem::create_directories(std::filesystem::path(base).parent_path());
    const auto save = [&](ParticleSet p, double t, long step, const char* suffix) {
      p.stress.clear();  // positions are compared; the stress would only double the file
      SnapshotMeta m;
      m.time = t;
      m.step = step;
      m.dp = s.dp;
      m.scene = s.name;
      write_snapshot(base + suffix, p, m);
    };
    save(c.early, 0.05, 0, "_t0.05.h5");
    save(c.late, c.time, c.steps, "_t0.50.h5");
    std::printf("  CPU half written to %s_t0.{05,50}.h5 (t %.4f s, %ld steps)\n", base.c_str(), c.time, c.steps);
  }
  return c;
}

void compare(bool dualsphysics, bool erosion = false, double deposit_speed = 0, bool wall_options = false,
             bool elastoplastic = false, bool mu_i = false, bool corrected_gradient = false, bool pore = false) {
  const std::string reference = reference_base();
  if (!cuda_available() && reference.empty()) GTEST_SKIP() << "no CUDA device visible: CPU-vs-CUDA comparison not run";
  SceneConfig s = pore           ? erosion_pore_dambreak3d_scene(0.02)
                  : erosion      ? erosion_dambreak3d_scene(0.02)
                  : elastoplastic ? granular_dambreak3d_scene(0.02)
                                  : dambreak3d_scene(0.02, dualsphysics);
  for (Material& m : s.materials) {
    m.deposit_speed = deposit_speed;
    if (mu_i) add_glass_bead_mu_i(m);  // the rate dependence of the validation tests
    if (corrected_gradient) m.velocity_gradient = VelocityGradient::corrected;
  }
  if (wall_options) {
    s.viscosity.wall_velocity = WallVelocity::extrapolated;
    s.viscosity.renormalise = true;
  }
  const ParticleSet p0 = build_particles(s);
  const CpuHalf cpu = cpu_half(s, p0, reference);
  if (!cuda_available()) GTEST_SKIP() << "no CUDA device visible: CUDA half not run (CPU half only)";
  auto gpu = make_engine(s, p0, Device::cuda);
  // A short stretch first: here the two must still agree closely, particle by particle.
  test::run_until(*gpu, 0.05);
  double early = 0;
  {
    const ParticleSet& a = cpu.early;
    const ParticleSet b = test::snapshot(*gpu);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) early = std::max(early, std::sqrt(norm2(a.pos[i] - b.pos[i])));
  }
  test::run_until(*gpu, 0.5);
  const ParticleSet& a = cpu.late;
  const ParticleSet b = test::snapshot(*gpu);
  ASSERT_EQ(a.size(), b.size());
  double worst = 0;
  size_t at = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double d = std::sqrt(norm2(a.pos[i] - b.pos[i]));
    if (d > worst) { worst = d; at = i; }
  }
  const Front fa = measure(a), fb = measure(b);
  if (erosion) {
    const size_t ea = entrained(a), eb = entrained(b);
    std::printf("  erosion: entrained bed particles CPU %zu, CUDA %zu (of %zu bed)\n", ea, eb,
                p0.count(Kind::bed));
    EXPECT_NEAR(double(eb), double(ea), (pore ? 0.01 : 0.05) * double(ea) + 2.0);
  }
  if (pore) {  // the transported field itself: the bed's mean p_w
    ASSERT_EQ(a.pore_pressure.size(), a.size()) << "the CPU half carries no pore pressure (a reference from before it?)";
    ASSERT_EQ(b.pore_pressure.size(), b.size());
    double sa = 0, sb = 0;
    for (size_t i = 0; i < a.size(); ++i)
      if (a.material[i] == 1) { sa += a.pore_pressure[i]; sb += b.pore_pressure[i]; }
    std::printf("  pore pressure: bed mean CPU %.2f Pa, CUDA %.2f Pa (%.3f%%)\n", sa / double(p0.count(Kind::bed)),
                sb / double(p0.count(Kind::bed)), 100 * (sb - sa) / sa);
    EXPECT_NEAR(sb, sa, 0.01 * std::abs(sa));
  }
  if (deposit_speed > 0) {
    const size_t ra = at_rest(a), rb = at_rest(b);
    std::printf("  deposition (v_d %.2f m/s): fluid at rest CPU %zu, CUDA %zu\n", deposit_speed, ra, rb);
    EXPECT_GT(ra, 0u) << "nothing deposited: the case does not exercise deposition";
    EXPECT_NEAR(double(rb), double(ra), 0.05 * double(ra) + 2.0);
  }
  std::printf("  %s: %zu particles; CPU t %.4f s (%ld steps), CUDA t %.4f s (%ld steps)\n",
              erosion ? "erosion (HBP + DP bed)" : corrected_gradient ? "mu(I) sand, corrected gradient" : mu_i ? "mu(I) sand" : elastoplastic ? "elastoplastic sand" : dualsphysics ? "dualsphysics settings" : "defaults", a.size(), cpu.time, cpu.steps,
              gpu->time(), gpu->steps());
  std::printf("  front CPU %.4f m, CUDA %.4f m (%.3f%%); mean x CPU %.4f, CUDA %.4f m\n", fa.front, fb.front,
              100 * (fb.front - fa.front) / fa.front, fa.mean_x, fb.mean_x);
  std::printf("  largest per-particle distance: %.3e m at t = 0.05 s; %.3e m at t = 0.5 s (particle %zu, %s)\n",
              early, worst, at, a.kind[at] == 0 ? "fluid" : "boundary");
  EXPECT_NEAR(fb.front, fa.front, 0.01 * fa.front);
  EXPECT_NEAR(fb.mean_x, fa.mean_x, 0.01 * fa.mean_x);
  EXPECT_LT(early, 0.1 * s.dp);
}

TEST(CpuVsCuda, DamBreak3DDualSPHysicsSettings) { compare(true); }
TEST(CpuVsCuda, DamBreak3DDefaults) { compare(false); }
TEST(CpuVsCuda, ErosionDamBreak3D) { compare(false, true); }
// The same with deposition on both materials: the slow tail behind the surge comes to rest.
TEST(CpuVsCuda, ErosionDamBreak3DDeposition) { compare(false, true, 1.0); }
// The erosion case with the bed's pore pressure transported (docs/pore_pressure.md): front and
// entrained bed within 1% (issue 36), and the bed's mean p_w within 1%.
TEST(CpuVsCuda, ErosionPorePressure3D) { compare(false, true, 0, false, false, false, false, true); }
// The same erosion case with extrapolated wall velocities and the renormalised viscous term
// (viscosity.wall_velocity, viscosity.renormalise): the wall sweep and the second moment on both.
TEST(CpuVsCuda, ErosionDamBreak3DWallVelocityRenormalised) { compare(false, true, 0, true); }
// Dry sand (rheology: elastoplastic) collapsing from the dam-break column onto walls whose
// pressure is extrapolated from the flow (walls.pressure): the stress field and the wall pass on both.
// (Until 2026-12-17 the tank had one wall layer, through which the CPU half leaked sand at
// t = 0.207 s; the scene now draws 3, as extrapolated walls need: docs/validation.md.)
TEST(CpuVsCuda, ElastoplasticCollapse3D) { compare(false, false, 0, false, true); }
// The same sand with the rate-dependent friction mu(I) on a no-slip floor (wall_velocity
// extrapolated), as the mu(I) validation tests run it: the inertial-number branch on both.
TEST(CpuVsCuda, ElastoplasticMuICollapse3D) { compare(false, false, 0, true, true, true); }
// The same with the kernel-gradient-corrected stress update (velocity_gradient: corrected).
TEST(CpuVsCuda, ElastoplasticMuICorrectedGradientCollapse3D) { compare(false, false, 0, true, true, true, true); }

// One step from the same random state on both backends: 4,096 fluid particles on a jittered
// lattice (up to 0.3 dp off it, so that no pair is closer than 0.4 dp) in a 3-D box periodic on all
// sides, velocities up to 0.5 m/s, densities rho0 +- 1%, no gravity; defaults otherwise (Wendland,
// artificial viscosity, density diffusion), Verlet at a fixed dt. Verlet's first step is an Euler
// step, so (v1 - v0) / dt is each particle's acceleration and (rho1 - rho0) / dt its drho/dt.
// Tolerance: float sums in another order, |CPU - CUDA| <= 1e-4 of the largest |a| (|drho/dt|)
// over the particles, plus the rounding of v1 and rho1 to float (2 ulp / dt).
TEST(CpuVsCuda, RandomParticlesOneStep) {
  if (!cuda_available()) GTEST_SKIP() << "no CUDA device visible: CPU-vs-CUDA pass comparison not run";
  const int side = 16;
  const double dp = 0.02, L = side * dp, dt = 1e-5;
  SceneConfig s;
  s.file = "<random particles>";
  s.name = "random-particles";
  s.dimension = 3;
  s.dp = dp;
  s.t_end = 1;
  s.gravity = {0, 0, 0};
  s.eos.c0 = 20;
  s.integrator.kind = IntegratorKind::verlet;
  s.integrator.dt_fixed = dt;
  s.domain.min = Vec3d{0, 0, 0};
  s.domain.max = Vec3d{L, L, L};
  s.domain.periodic = {true, true, true};
  std::mt19937 rng(20261221);
  std::uniform_real_distribution<double> jitter(-0.3 * dp, 0.3 * dp), speed(-0.5, 0.5), drho(-0.01, 0.01);
  ParticleSet p0;
  for (int k = 0; k < side; ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) {
        p0.pos.push_back({(i + 0.5) * dp + jitter(rng), (j + 0.5) * dp + jitter(rng), (k + 0.5) * dp + jitter(rng)});
        p0.vel.push_back({float(speed(rng)), float(speed(rng)), float(speed(rng))});
        p0.rho.push_back(float(s.eos.rho0 * (1 + drho(rng))));
        p0.id.push_back(uint32_t(p0.id.size()));
        p0.kind.push_back(uint8_t(Kind::fluid));
        p0.group.push_back(0);
        p0.material.push_back(0);
      }
  auto cpu = make_engine(s, p0, Device::cpu);
  auto gpu = make_engine(s, p0, Device::cuda);
  cpu->step();
  gpu->step();
  ASSERT_DOUBLE_EQ(cpu->dt(), dt);
  ASSERT_DOUBLE_EQ(gpu->dt(), dt);
  const ParticleSet a = test::snapshot(*cpu), b = test::snapshot(*gpu);
  ASSERT_EQ(a.size(), p0.size());
  ASSERT_EQ(b.size(), p0.size());
  std::vector<Vec3d> acc_a(a.size()), acc_b(a.size());
  std::vector<double> dr_a(a.size()), dr_b(a.size());
  double acc_max = 0, dr_max = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    acc_a[i] = (to_double(a.vel[i]) - to_double(p0.vel[i])) * (1 / dt);
    acc_b[i] = (to_double(b.vel[i]) - to_double(p0.vel[i])) * (1 / dt);
    dr_a[i] = (double(a.rho[i]) - p0.rho[i]) / dt;
    dr_b[i] = (double(b.rho[i]) - p0.rho[i]) / dt;
    acc_max = std::max(acc_max, std::sqrt(norm2(acc_a[i])));
    dr_max = std::max(dr_max, std::abs(dr_a[i]));
  }
  ASSERT_GT(acc_max, 0.0) << "no force: the case does not exercise the passes";
  ASSERT_GT(dr_max, 0.0);
  const double ulp_v = 0.5 * 1.2e-7, ulp_rho = 1.2e-7 * s.eos.rho0 * 1.02;
  double worst_acc = 0, worst_dr = 0;
  size_t bad = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double da = std::sqrt(norm2(acc_a[i] - acc_b[i])), dd = std::abs(dr_a[i] - dr_b[i]);
    worst_acc = std::max(worst_acc, da);
    worst_dr = std::max(worst_dr, dd);
    const bool ok = da <= 1e-4 * acc_max + 2 * ulp_v / dt && dd <= 1e-4 * dr_max + 2 * ulp_rho / dt;
    if (!ok && bad++ < 5)
      ADD_FAILURE() << "particle " << i << ": |a| CPU " << std::sqrt(norm2(acc_a[i])) << ", difference " << da
                    << " m/s2; drho/dt CPU " << dr_a[i] << ", CUDA " << dr_b[i];
  }
  std::printf("  random particles, %zu, one step: largest |a| %.3e m/s2, |drho/dt| %.3e kg/m3/s; largest CPU-CUDA "
              "difference %.3e m/s2 (%.1e of it), %.3e kg/m3/s (%.1e of it)\n",
              a.size(), acc_max, dr_max, worst_acc, worst_acc / acc_max, worst_dr, worst_dr / dr_max);
  EXPECT_EQ(bad, 0u);
}

}  // namespace
}  // namespace sekiryu

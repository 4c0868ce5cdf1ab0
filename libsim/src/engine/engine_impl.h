#pragma once
// The one time loop, generic over the backend (CpuBackend, CudaBackend). Included by exactly
// one translation unit per backend; nothing here is backend specific.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>
#include <utility>
#include <vector>

#include "sekiryu/sim/engine.h"
#include "cell_index.h"
#include "inflow.h"
#include "passes.h"
#include "rheology/yield.h"

namespace sekiryu::detail {

template <class T> struct TypeTag { using type = T; };

// The kernel, the first of the runtime choices below; alone for passes that no other choice
// specialises (the implicit viscous solve).
template <class F>
void dispatch_kernel(const SceneConfig& s, F&& f) {
  switch (s.kernel.kind) {
    case KernelKind::wendland: return f(TypeTag<sph::WendlandC2>{});
    case KernelKind::cubic: return f(TypeTag<sph::CubicSpline>{});
  }
}

// Runtime scene choices -> compile-time specialisations, in one place (STYLE.md 5).
// Rheology (materials) is a fourth axis; it never meets SPS (the parser refuses the pair), so
// that variant is not compiled.
template <class F>
void dispatch_physics(const SceneConfig& s, F&& f) {
  auto with_r = [&](auto k, auto v, auto d) {
    if constexpr (decltype(v)::value != ViscosityKind::laminar_sps) {
      if (s.rheology_enabled()) return f(k, v, d, std::true_type{});
    }
    return f(k, v, d, std::false_type{});
  };
  auto with_ddt = [&](auto k, auto v) {
    switch (s.density_diffusion.kind) {
      case DensityDiffusionKind::none:
        return with_r(k, v, std::integral_constant<DensityDiffusionKind, DensityDiffusionKind::none>{});
      case DensityDiffusionKind::molteni:
        return with_r(k, v, std::integral_constant<DensityDiffusionKind, DensityDiffusionKind::molteni>{});
      case DensityDiffusionKind::fourtakas:
        return with_r(k, v, std::integral_constant<DensityDiffusionKind, DensityDiffusionKind::fourtakas>{});
    }
  };
  auto with_visc = [&](auto k) {
    switch (s.viscosity.kind) {
      case ViscosityKind::artificial:
        return with_ddt(k, std::integral_constant<ViscosityKind, ViscosityKind::artificial>{});
      case ViscosityKind::laminar:
        return with_ddt(k, std::integral_constant<ViscosityKind, ViscosityKind::laminar>{});
      case ViscosityKind::laminar_sps:
        return with_ddt(k, std::integral_constant<ViscosityKind, ViscosityKind::laminar_sps>{});
    }
  };
  return dispatch_kernel(s, with_visc);
}

// Elastoplastic shear modulus: the scene's, or Poisson's ratio 0.3 on the EOS bulk modulus
// rho0 c0^2 (like c0, a numerical stiffness: docs/rheology.md#elastoplastic-granular-material). 0 for other laws.
inline double elastic_shear_modulus(const Derived& d, const Material& m) {
  if (m.rheology != RheologyKind::elastoplastic) return 0.0;
  if (m.shear_modulus > 0) return m.shear_modulus;
  const double nu = 0.3;
  return 3.0 * m.rho0 * d.c0 * d.c0 * (1.0 - 2.0 * nu) / (2.0 * (1.0 + nu));
}

// One material's constants for the particle loops (docs/rheology.md).
inline rheo::MaterialParams material_params(const SceneConfig& s, const Derived& d, const Material& m) {
  rheo::MaterialParams mp{};
  mp.eos = sph::Tait::make(float(m.rho0), float(d.c0), float(s.eos.gamma));
  mp.mass = float(m.rho0 * std::pow(s.dp, s.dimension));
  mp.inv_b = float(s.eos.gamma / (m.rho0 * d.c0 * d.c0));
  mp.law = uint8_t(m.rheology == RheologyKind::newtonian ? rheo::newtonian
                   : m.rheology == RheologyKind::bingham ? rheo::bingham
                   : m.rheology == RheologyKind::cross   ? rheo::cross
                   : m.rheology == RheologyKind::herschel_bulkley ? rheo::herschel_bulkley
                   : m.rheology == RheologyKind::hbp ? rheo::hbp
                                                     : rheo::elastoplastic);
  mp.erodible = m.erodible;
  mp.mu = float(m.mu);
  mp.mu_inf = float(m.mu_inf);
  mp.n = float(m.n);
  mp.m = float(m.m);
  // Automatic cap: the viscous limit coef h^2 / nu equals the acoustic limit cfl h / c0, so a
  // yield-stress material never makes the step smaller than the fluid already needs.
  const double cap = viscosity_cap(s, d, m);
  mp.mu_max = float(m.rheology == RheologyKind::newtonian ? std::max(cap, m.mu) : cap);
  const rheo::YieldCriterion yc = rheo::yield_criterion(m, s.dimension);
  mp.yield_a = float(yc.a);
  mp.yield_k = float(yc.k);
  mp.yield_a2 = m.phi_2 > 0 ? float(rheo::yield_friction(m, m.phi_2, s.dimension)) : mp.yield_a;
  mp.grain_dq = float(m.grain_diameter * std::sqrt(m.grain_density > 0 ? m.grain_density : m.rho0));
  mp.i0 = float(m.i0);
  mp.p_eff = float(yc.p_eff);
  mp.deposit_speed2 = float(m.deposit_speed * m.deposit_speed);
  mp.two_g = float(2.0 * elastic_shear_modulus(d, m));
  // Only the elastoplastic branch reads the flag; the parser refuses the key on other rheologies.
  mp.corrected_gradient = m.velocity_gradient == VelocityGradient::corrected;
  if (m.rheology == RheologyKind::elastoplastic) mp.mu = 0.0f;
  return mp;
}

template <class B>
class EngineT final : public Engine {
  template <class T> using Buf = typename B::template Buffer<T>;

 public:
  EngineT(const SceneConfig& scene, const ParticleSet& ps, Device dev)
      : scene_(scene), d_(derive(scene, ps)), run_(run_constants(scene, d_)), dev_(dev), n_(uint32_t(ps.size())) {
    id_end_ = n_ ? ps.id[n_ - 1] + 1 : 0;
    inflow_ = plan_inflow(scene_, d_, ps);
    inflow_id0_ = id_end_;
    crossed_.assign(inflow_.slabs.size(), 0);
    inflow_volume_.assign(inflow_.empty() ? 0 : std::max<size_t>(1, scene_.materials.size()), 0.0);
    // Buffers hold what the inlets feed by the end time; the loops run over the n_ present.
    cap_ = n_ + uint32_t(inflow_.particles);
    const Activity a = scene_.neighbours.activity;
    activity_ = a == Activity::on || (a == Activity::automatic && 2 * ps.count(Kind::boundary_fixed) > ps.size());
    allocate();
    upload(ps);
    if (scene_.domain.terrain_outflow) {
      // A grid column narrower than dp can fall between the terrain's particle columns, and fluid
      // over it would count as off the terrain.
      const GridView g = gview();
      if (g.cx < scene_.dp * (1 - 1e-9) || (scene_.dimension == 3 && g.cy < scene_.dp * (1 - 1e-9)))
        throw InputError(scene_.file + ": domain.terrain_outflow needs grid cells at least dp wide (cells of " +
                         std::to_string(std::min(g.cx, scene_.dimension == 3 ? g.cy : g.cx)) + " m at dp " +
                         std::to_string(scene_.dp) + " m: lower neighbours.cells_per_support or raise kernel.h_over_dp)");
      make_terrain_floor(ps);
    }
    setup_params();
    if (!pw_.empty()) start_pore(ps);
  }

  void step() override {
    feed();  // a fresh run's first step: the inlets' buffers
    auto t0 = clock();
    sort_and_reorder();
    auto t1 = lap(t0, times_.sort);
    build_cells();
    auto t2 = lap(t1, times_.neighbours);
    stress_dt_ = float(dt_);  // the elastoplastic stress catches up with the time since the last step
    compute_forces();
    stress_dt_ = 0.0f;
    if (!deposit_.empty())
      B::for_each(n_, RestPass{vel_.data(), vel_m1_.empty() ? nullptr : vel_m1_.data(), kind_.data(), deposit_.data()});
    const double dt = next_dt();
    auto t3 = lap(t2, times_.forces);
    StepParams sp = step_params(dt);
    const ParticlesView pv = pview();
    if (scene_.integrator.kind == IntegratorKind::verlet) {
      const bool euler = fresh_start_ || (steps_ + 1) % scene_.integrator.verlet_ns == 0;
      fresh_start_ = false;
      B::for_each(n_, VerletPass{pv, fout(), vel_m1_.data(), rho_m1_.data(), sp, euler});
      lap(t3, times_.integrate);
    } else {
      B::for_each(n_, SymplecticPredictPass{pv, fout(), vel0_.data(), rho0_.data(), sp});
      auto t4 = lap(t3, times_.integrate);
      compute_forces();
      auto t5 = lap(t4, times_.forces);
      B::for_each(n_, SymplecticCorrectPass{pv, fout(), vel0_.data(), rho0_.data(), sp});
      auto t6 = lap(t5, times_.integrate);
      if (scene_.viscosity.implicit) {
        solve_viscous(dt);
        lap(t6, times_.forces);  // the viscous force, solved
      }
    }
    if (!pw_.empty()) {
      auto t7 = clock();
      advance_pore(dt);
      lap(t7, times_.forces);
    }
    if (!yield_.empty())
      B::for_each(n_, BedYieldPass{kind_.data(), group_.data(), yield_.data(), deposit_.empty() ? nullptr : deposit_.data()});
    time_ += dt;
    dt_ = dt;
    ++steps_;
    feed();
  }

  double time() const override { return time_; }
  double dt() const override { return dt_; }
  long steps() const override { return steps_; }
  size_t size() const override { return n_; }
  const Derived& derived() const override { return d_; }
  Device device() const override { return dev_; }
  void set_profiling(bool on) override { profile_ = on; }
  void synchronize() const override { B::sync(); }
  void resume_at(double t, long steps, double dt, uint32_t first_inflow_id) override {
    time_ = t;
    steps_ = steps;
    dt_ = dt;  // the elastoplastic stress's first advance covers the step before the checkpoint
    // A checkpoint after a step holds every slab due by its time, and those at the section are
    // fluid (feed() runs at the end of each step); the initial one (step 0) holds none yet.
    inflow_id0_ = first_inflow_id;
    if (steps > 0) {
      std::fill(inflow_volume_.begin(), inflow_volume_.end(), 0.0);
      next_slab_ = 0;
      for (size_t k = 0; k < inflow_.slabs.size() && inflow_.slabs[k].t_emit <= t; ++k) {
        const InflowSlab& sl = inflow_.slabs[k];
        next_slab_ = k + 1;
        crossed_[k] = sl.t_cross <= t;
        if (crossed_[k]) inflow_volume_[inflow_.inlets[sl.inlet].material] += sl.count * inflow_.particle_volume;
      }
      first_open_ = 0;
      while (first_open_ < next_slab_ && crossed_[first_open_]) ++first_open_;
      if (id_end_ < inflow_id0_) id_end_ = inflow_id0_;
    }
    fresh_start_ = true;
    // The deposition state is not in the snapshot: rebuilt from the velocities (a source still
    // at rest behind a gate would count as deposited too: restart such a scene from before its
    // release, or from the start).
    if (!deposit_.empty() && t > 0)
      B::for_each(n_, RestartDepositPass{vel_.data(), kind_.data(), material_.data(), rheo_view()});
  }
  PhaseTimes phase_times() const override { return times_; }
  void reset_phase_times() override { times_ = PhaseTimes{}; }

  SnapshotMeta meta() const override {
    SnapshotMeta m;
    m.time = time_; m.step = steps_; m.dt = dt_; m.dp = scene_.dp; m.h = d_.h;
    m.rho0 = scene_.eos.rho0; m.mass = d_.mass; m.dimension = scene_.dimension;
    m.scene = scene_.name; m.scene_file = scene_.file;
    m.run = run_;
    m.inflow = inflow_volume_;
    return m;
  }

  size_t device_bytes() const override {
    size_t b = x_.bytes() + y_.bytes() + z_.bytes() + vel_.bytes() + rho_.bytes() + id_.bytes() +
               kind_.bytes() + group_.bytes() + material_.bytes() + mu_.bytes() + yield_.bytes() + deposit_.bytes() + acc_.bytes() + drho_.bytes() + vsig_.bytes() +
               key_.bytes() + perm_.bytes() + tmp_.bytes() + cells_.bytes() + vel_m1_.bytes() +
               rho_m1_.bytes() + vel0_.bytes() +
               rho0_.bytes() + tau_.bytes() + wall_vel_.bytes() + stress_.bytes() + imp_r_.bytes() +
               imp_d_.bytes() + imp_q_.bytes() + imp_diag_.bytes() + pw_.bytes() + pw_rate_.bytes();
    return b + backend_.scratch_bytes();
  }

  void download(ParticleSet& out) const override {
    ParticleSet s;
    s.resize(n_);
    std::vector<double> x(n_), y(n_), z(n_);
    B::download(x.data(), x_.data(), n_);
    B::download(y.data(), y_.data(), n_);
    B::download(z.data(), z_.data(), n_);
    B::download(s.vel.data(), vel_.data(), n_);
    B::download(s.rho.data(), rho_.data(), n_);
    B::download(s.id.data(), id_.data(), n_);
    B::download(s.kind.data(), kind_.data(), n_);
    B::download(s.group.data(), group_.data(), n_);
    if (!material_.empty()) B::download(s.material.data(), material_.data(), n_);
    // Back to id order: ids are unique below id_end_, with gaps where particles left (outflow).
    std::vector<uint32_t> at(id_end_, ~0u);
    for (uint32_t i = 0; i < n_; ++i) at[s.id[i]] = i;
    std::vector<uint32_t> order;
    order.reserve(n_);
    for (uint32_t k = 0; k < id_end_; ++k)
      if (at[k] != ~0u) order.push_back(at[k]);
    out.resize(n_);
    for (uint32_t j = 0; j < n_; ++j) {
      const uint32_t i = order[j];
      out.pos[j] = {x[i], y[i], z[i]};
      out.vel[j] = s.vel[i]; out.rho[j] = s.rho[i]; out.id[j] = s.id[i];
      out.kind[j] = s.kind[i]; out.group[j] = s.group[i]; out.material[j] = s.material[i];
    }
    out.pore_pressure.clear();
    if (!pw_.empty()) {
      std::vector<float> t(n_);
      B::download(t.data(), pw_.data(), n_);
      out.pore_pressure.resize(n_);
      for (uint32_t j = 0; j < n_; ++j) out.pore_pressure[j] = t[order[j]];
    }
    out.stress.clear();
    if (!stress_.empty()) {
      std::vector<sph::Sym3> t(n_);
      B::download(t.data(), stress_.data(), n_);
      out.stress.resize(n_);
      for (uint32_t j = 0; j < n_; ++j) {
        const sph::Sym3& a = t[order[j]];
        out.stress[j] = DeviatoricStress{a.xx, a.xy, a.xz, a.yy, a.yz, a.zz};
      }
    }
  }

  ImplicitReport implicit_viscosity() override {
    const ImplicitReport r = implicit_;
    implicit_ = ImplicitReport{};
    return r;
  }

  // Public so that CUDA can instantiate the device code it launches (nvcc restriction on
  // private member templates that launch kernels).
  // Backward-Euler viscous step over dt (implicit_viscosity.h), with the effective viscosities of
  // the corrector's evaluation: preconditioned conjugate gradients from v*.
  template <class K>
  void solve_viscous_impl(double dt) {
    const K k = K::make(float(d_.h), scene_.dimension);
    const ParticlesView pv = pview();
    const GridView g = gview();
    const RheoView rv = rheo_view();
    const ImplicitView iv = implicit_view();
    const float fdt = float(dt);
    const ImplicitSystem<K> sys{pv, g, fp_, k, rv, iv, fdt};
    const CgSums s0 = backend_.reduce(n_, CgSums{0, 0, 0}, ImplicitStartPass<K>{sys}, CgSumsAdd{});
    const double tol = scene_.viscosity.implicit_tolerance;
    // Stop at tol of the RMS velocity, or of 1 um/s where everything is (nearly) at rest.
    const double stop = tol * tol * (s0.b + s0.c * 1e-12);
    double rz = s0.a;
    long it = 0;
    const long max_it = scene_.viscosity.implicit_max_iterations;
    while (rz > stop && it < max_it) {
      const CgSums dq = backend_.reduce(n_, CgSums{0, 0, 0}, ImplicitProductPass<K>{sys}, CgSumsAdd{});
      if (!(dq.a > 0)) break;  // d = 0 to rounding: converged
      const double alpha = rz / dq.a;
      const CgSums r1 = backend_.reduce(n_, CgSums{0, 0, 0}, ImplicitUpdatePass{vel_.data(), iv, float(alpha)}, CgSumsAdd{});
      ++it;
      if (r1.a <= stop) { rz = r1.a; break; }
      B::for_each(n_, ImplicitDirectionPass{iv, float(r1.a / rz)});
      rz = r1.a;
    }
    B::for_each(n_, ImplicitPositionPass{pv, iv, rv, g, 0.5 * dt});
    ++implicit_.solves;
    implicit_.iterations += it;
    implicit_.max_iterations = std::max(implicit_.max_iterations, it);
    if (rz > stop) ++implicit_.unconverged;
  }

  // The pore pressure over the step dt (materials[].pore_pressure): explicit sub-steps of at most
  // pore_water.diffusion_cfl h^2 / D_max, each a rate sweep and an update; the strain term is the
  // density rate the integrator has just applied.
  template <class K>
  void advance_pore_impl(double dt) {
    const K k = K::make(float(d_.h), scene_.dimension);
    const ParticlesView pv = pview();
    const GridView g = gview();
    const RheoView rv = rheo_view();
    const PoreView po = pore_view();
    const long m = std::max(1L, long(std::ceil(dt / pore_dt_ * (1 - 1e-9))));
    const float sub = float(dt / double(m));
    for (long s = 0; s < m; ++s) {
      B::for_each(n_, PoreRatePass<K>{pv, g, fp_, k, rv, po, drho_.data()});
      B::for_each(n_, PoreUpdatePass{kind_.data(), material_.data(), rho_.data(), rv, po, sub});
    }
  }

  template <class K, ViscosityKind V, DensityDiffusionKind D, bool R>
  void forces_impl() {
    const K k = K::make(float(d_.h), scene_.dimension);
    const ParticlesView pv = pview();
    const GridView g = gview();
    // First the walls: their pressure (walls.pressure: extrapolated) and viscous velocity, which
    // the SPS and rheology passes read too.
    if (scene_.walls.pressure == WallPressure::extrapolated)
      B::for_each(n_, WallPressurePass<K>{pv, g, fp_, k, rheo_view()});
    if (!wall_vel_.empty()) B::for_each(n_, WallVelocityPass<K>{pv, g, fp_, k, wall_vel_.data()});
    if constexpr (V == ViscosityKind::laminar_sps) {
      B::for_each(n_, SpsPass<K>{pv, g, fp_, k, tau_.data(), float(scene_.dp),
                                 float(scene_.viscosity.cs), float(scene_.viscosity.ci)});
    }
    if constexpr (R) B::for_each(n_, RheologyPass<K>{pv, g, fp_, k, rheo_view()});
    if (activity_)
      B::for_each(n_, ForcePass<K, V, D, R, true>{pv, g, fout(), fp_, k, tau_.data(), rheo_view()});
    else
      B::for_each(n_, ForcePass<K, V, D, R, false>{pv, g, fout(), fp_, k, tau_.data(), rheo_view()});
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point clock() const {
    if (profile_) B::sync();
    return Clock::now();
  }
  Clock::time_point lap(Clock::time_point t0, double& acc) const {
    if (!profile_) return t0;
    B::sync();
    const auto t1 = Clock::now();
    acc += std::chrono::duration<double>(t1 - t0).count();
    return t1;
  }

  void allocate() {
    const uint32_t n = cap_;
    for (auto* b : {&x_, &y_, &z_}) b->resize(n);
    vel_.resize(n); rho_.resize(n); id_.resize(n); kind_.resize(n); group_.resize(n);
    acc_.resize(n); drho_.resize(n); vsig_.resize(n); key_.resize(n); perm_.resize(n);
    // One scratch buffer serves every reorder: 8 bytes (a double) per particle is the widest
    // component that moves alone; Vec3f moves as 12 bytes, so size for the larger.
    tmp_.resize(size_t(n) * 3);
    cells_.set_columns(uint32_t(d_.ncell[0]) * uint32_t(d_.ncell[1]), uint32_t(d_.ncell[2]));
    // Module fields exist only when the scene enables the module.
    if (scene_.integrator.kind == IntegratorKind::verlet) {
      vel_m1_.resize(n); rho_m1_.resize(n);
    } else {
      vel0_.resize(n); rho0_.resize(n);
    }
    if (scene_.viscosity.kind == ViscosityKind::laminar_sps) tau_.resize(n);
    if (scene_.viscosity.wall_velocity == WallVelocity::extrapolated) wall_vel_.resize(n);
    if (scene_.rheology_enabled()) {
      material_.resize(n);
      mu_.resize(n);
      if (scene_.has_erodible() || scene_.has_deposition()) yield_.resize(n);
      if (scene_.has_elastoplastic()) stress_.resize(n);  // filled by upload()
      if (scene_.viscosity.implicit) {
        imp_r_.resize(n); imp_d_.resize(n); imp_q_.resize(n); imp_diag_.resize(n);
      }
      if (scene_.has_pore_pressure()) {
        pw_.resize(n);
        pw_rate_.resize(n);
      }
      if (scene_.has_deposition()) {
        deposit_.resize(n);
        B::for_each(n_, FillPass<uint8_t>{deposit_.data(), 0});
      }
    }
  }

  void upload(const ParticleSet& ps) {
    std::vector<double> c(n_);
    for (int a = 0; a < 3; ++a) {
      for (uint32_t i = 0; i < n_; ++i) c[i] = component(ps.pos[i], a);
      B::upload((a == 0 ? x_ : a == 1 ? y_ : z_).data(), c.data(), n_);
    }
    B::upload(vel_.data(), ps.vel.data(), n_);
    B::upload(rho_.data(), ps.rho.data(), n_);
    B::upload(id_.data(), ps.id.data(), n_);
    B::upload(kind_.data(), ps.kind.data(), n_);
    B::upload(group_.data(), ps.group.data(), n_);
    if (!material_.empty()) B::upload(material_.data(), ps.material.data(), n_);
    if (!stress_.empty()) {  // a snapshot's stress (a restart), else an unstressed start
      if (ps.stress.size() == n_) {
        std::vector<sph::Sym3> s(n_);
        for (uint32_t i = 0; i < n_; ++i) {
          const DeviatoricStress& t = ps.stress[i];
          s[i] = sph::Sym3{t.xx, t.xy, t.xz, t.yy, t.yz, t.zz};
        }
        B::upload(stress_.data(), s.data(), n_);
      } else {
        B::for_each(n_, FillPass<sph::Sym3>{stress_.data(), sph::Sym3{0, 0, 0, 0, 0, 0}});
      }
    }
    if (scene_.integrator.kind == IntegratorKind::verlet) {
      B::copy(vel_m1_.data(), vel_.data(), n_);
      B::copy(rho_m1_.data(), rho_.data(), n_);
    }
  }

  void setup_params() {
    const auto& s = scene_;
    fp_.h = float(d_.h);
    fp_.eta2 = float(0.01 * d_.h * d_.h);
    fp_.r2max = float(4.0 * d_.h * d_.h);
    fp_.mass = float(d_.mass);
    fp_.c0 = float(d_.c0);
    fp_.alpha = float(s.viscosity.alpha);
    fp_.nu = float(s.viscosity.nu);
    fp_.dh_c0 = float(s.density_diffusion.delta * d_.h * d_.c0);
    fp_.rho0 = float(s.eos.rho0);
    fp_.inv_b = float(1.0 / d_.b);
    fp_.inv_gamma = float(1.0 / s.eos.gamma);
    fp_.gravity = to_float(s.gravity);
    fp_.visc_boundary = s.viscosity.boundary;
    static_assert(uint8_t(PairMean::geometric) == rheo::pair_geometric &&
                  uint8_t(PairMean::arithmetic) == rheo::pair_arithmetic);
    fp_.pair_mean = uint8_t(s.viscosity.pair_mean);
    fp_.visc_renorm = s.viscosity.renormalise ? float(s.dimension) : 0.0f;
    fp_.visc_implicit = s.viscosity.implicit;
    fp_.eos = sph::Tait::make(float(s.eos.rho0), float(d_.c0), float(s.eos.gamma));
    rv_ = RheoView{};
    for (size_t m = 0; m < s.materials.size(); ++m) rv_.mat[m] = material_params(s, d_, s.materials[m]);
    // An elastic solid carries a P wave faster than the EOS's sound: sqrt(c0^2 + 4 G / (3 rho0)).
    pore_ = PoreView{};
    pore_.naive = s.pore_water.laplacian == PoreLaplacian::naive;
    for (size_t m = 0; m < s.materials.size(); ++m) {
      const Material& mt = s.materials[m];
      const PoreCoefficients pc = pore_coefficients(s, d_, mt);
      PoreMaterial& pm = pore_.mat[m];
      pm.on = mt.pore_pressure != PoreForm::off;
      pm.liquid = mt.rheology == RheologyKind::newtonian;
      rv_.pore_on[m] = pm.on;
      if (!pm.on) continue;
      pm.diffusivity = float(pc.diffusivity);
      pm.stiffness = float(pc.stiffness);
      // pore_pressure_start zero: no static field, and walls that do not feed one.
      const double sat = mt.pore_pressure_start == PoreStart::zero ? 0.0 : mt.water_content / mt.porosity;
      pm.relax = mt.pore_pressure_start == PoreStart::drained;
      pm.start_ratio = float(sat * mt.pore_fluid_rho0 / mt.rho0);
      pm.gamma_s = to_float(s.gravity * (sat * mt.pore_fluid_rho0));
    }
    pore_dt_ = pore_diffusion_dt(s, d_);
    c_signal_ = d_.c0;
    for (const Material& m : s.materials)
      if (m.rheology == RheologyKind::elastoplastic)
        c_signal_ = std::max(c_signal_, std::sqrt(d_.c0 * d_.c0 + 4.0 * elastic_shear_modulus(d_, m) / (3.0 * m.rho0)));
  }

  RheoView rheo_view() {
    RheoView v = rv_;
    v.mu = mu_.data();
    v.yield = yield_.empty() ? nullptr : yield_.data();
    v.deposit = deposit_.empty() ? nullptr : deposit_.data();
    v.stress = stress_.empty() ? nullptr : stress_.data();
    v.stress_dt = stress_dt_;
    v.wall_pressure = scene_.walls.pressure == WallPressure::extrapolated;
    v.pw = pw_.empty() ? nullptr : pw_.data();
    return v;
  }

  PoreView pore_view() {
    PoreView v = pore_;
    v.pw = pw_.data();
    v.rate = pw_rate_.data();
    return v;
  }
  void advance_pore(double dt) {
    dispatch_kernel(scene_, [&](auto k) { this->template advance_pore_impl<typename decltype(k)::type>(dt); });
  }
  // A snapshot's pore pressure (a restart), else the static share of each particle's pressure,
  // relaxed where a material starts drained.
  void start_pore(const ParticleSet& ps) {
    if (ps.pore_pressure.size() == n_) {
      B::upload(pw_.data(), ps.pore_pressure.data(), n_);
      return;
    }
    B::for_each(n_, PoreStartPass{kind_.data(), material_.data(), rho_.data(), rheo_view(), pore_view(), id_.data(), 0, 0});
    bool relax = false;
    for (size_t m = 0; m < scene_.materials.size(); ++m) relax = relax || pore_.mat[m].relax;
    if (!relax) return;
    sort_and_reorder();
    build_cells();
    dispatch_kernel(scene_, [&](auto k) { this->template relax_pore_impl<typename decltype(k)::type>(); });
  }
  // The diffusion alone (no strain term) at the sub-step until the field is steady. Late in a
  // relaxation what is left decays as exp(-t / tau) and |dp_w/dt| is that over tau, so once the
  // pseudo-time t passes tau, max |dp_w/dt| t bounds what is left from above.
  template <class K>
  void relax_pore_impl() {
    const K k = K::make(float(d_.h), scene_.dimension);
    const ParticlesView pv = pview();
    const GridView g = gview();
    const RheoView rv = rheo_view();
    PoreView po = pore_view();
    po.relaxing = true;
    const float sub = float(pore_dt_);
    const PoreWaterConfig& cfg = scene_.pore_water;
    double t = 0, residual = 0;
    long sweeps = 0;
    for (;;) {
      B::for_each(n_, PoreRatePass<K>{pv, g, fp_, k, rv, po, drho_.data()});
      ++sweeps;
      if (sweeps % 64 == 0 || sweeps >= cfg.relax_max_iterations) {
        const PoreResidual r = backend_.reduce(n_, PoreResidual{0.0f, 0.0f}, PoreResidualOf{kind_.data(), material_.data(), po},
                                               PoreResidualMax{});
        residual = r.pw > 0 ? double(r.rate) * std::max(t, double(sub)) / double(r.pw) : 0.0;
        if (residual <= cfg.relax_tolerance) break;
        if (sweeps >= cfg.relax_max_iterations) {
          std::ostringstream os;
          os << scene_.file << ": pore_pressure_start: drained: the pore pressure has not settled after "
             << sweeps << " sweeps (pore_water.relax_max_iterations; pseudo-time " << t << " s): residual "
             << residual << " of the largest |p_w| " << r.pw << " Pa, above pore_water.relax_tolerance "
             << cfg.relax_tolerance;
          throw SimulationError(os.str());
        }
      }
      B::for_each(n_, PoreUpdatePass{kind_.data(), material_.data(), rho_.data(), rv, po, sub});
      t += sub;
    }
    relax_ = {sweeps, t, residual};
  }
  PoreRelaxReport pore_relaxation() const override { return relax_; }

  // v* lives in the acceleration buffer: nothing reads it between the corrector and the next
  // force evaluation.
  ImplicitView implicit_view() {
    return {acc_.data(), imp_r_.data(), imp_d_.data(), imp_q_.data(), imp_diag_.data()};
  }
  void solve_viscous(double dt) {
    dispatch_kernel(scene_, [&](auto k) { this->template solve_viscous_impl<typename decltype(k)::type>(dt); });
  }

  ParticlesView pview() {
    return {x_.data(), y_.data(), z_.data(), vel_.data(), rho_.data(), id_.data(), kind_.data(),
            group_.data(), material_.empty() ? nullptr : material_.data(),
            wall_vel_.empty() ? nullptr : wall_vel_.data()};
  }
  ForceOut fout() { return {acc_.data(), drho_.data(), vsig_.data()}; }
  GridView gview() const {
    GridView g{};
    g.ox = d_.domain_min.x; g.oy = d_.domain_min.y; g.oz = d_.domain_min.z;
    g.lx = d_.domain_max.x - g.ox; g.ly = d_.domain_max.y - g.oy; g.lz = d_.domain_max.z - g.oz;
    g.nx = d_.ncell[0]; g.ny = d_.ncell[1]; g.nz = d_.ncell[2];
    g.reach = scene_.neighbours.cells_per_support;
    g.cx = g.lx / g.nx; g.cy = g.ly / g.ny; g.cz = g.lz / g.nz;
    g.px = scene_.domain.periodic[0]; g.py = scene_.domain.periodic[1]; g.pz = scene_.domain.periodic[2];
    cells_.attach(g);
    if (activity_) {
      g.near = cells_.near();
      g.pkey = key_.data();
    }
    return g;
  }

  template <class T>
  void reorder(Buf<T>& b) {
    T* tmp = reinterpret_cast<T*>(tmp_.data());
    B::for_each(n_, GatherPass<T>{tmp, b.data(), perm_.data()});
    B::copy(b.data(), tmp, n_);
  }

  void sort_and_reorder() {
    // The z cells ride in the reorder scratch: it is free until the sort's gathers.
    uint32_t* iz = tmp_.data();
    B::for_each(n_, KeyPass{pview(), gview(), key_.data(), iz, floor_.empty() ? nullptr : floor_.data(), float(2 * d_.h)});
    const uint32_t nc = cells_.compact(backend_, n_, key_.data(), iz);
    backend_.sort(key_.data(), perm_.data(), n_, nc);
    if (n_ > 0 && B::read(key_.data() + (n_ - 1)) >= nc) {
      reorder_all();  // keep the state consistent for the report
      if (!scene_.domain.any_outflow()) throw SimulationError(describe_bad_particle());
      // The flagged particles sort last: [first, n_). Remove them, or stop on one that may not leave.
      cells_.build(key_.data(), n_);
      const uint32_t first = cells_.end_of_cells();
      take_leaving(first);
      n_ = first;
      return;
    }
    reorder_all();
  }

  // The particles [first, n_) the key pass flagged: each leaves through an outflow face or the
  // terrain test, or stops the run (a stop face, a boundary particle, a non-finite state).
  void take_leaving(uint32_t first) {
    const uint32_t m = n_ - first;
    std::vector<double> x(m), y(m), z(m);
    std::vector<Vec3f> v(m);
    std::vector<float> r(m);
    std::vector<uint32_t> id(m);
    std::vector<uint8_t> kind(m), mat(m, 0), grp(m);
    B::download(x.data(), x_.data() + first, m);
    B::download(y.data(), y_.data() + first, m);
    B::download(z.data(), z_.data() + first, m);
    B::download(v.data(), vel_.data() + first, m);
    B::download(r.data(), rho_.data() + first, m);
    B::download(id.data(), id_.data() + first, m);
    B::download(kind.data(), kind_.data() + first, m);
    B::download(grp.data(), group_.data() + first, m);
    if (!material_.empty()) B::download(mat.data(), material_.data() + first, m);
    const GridView g = gview();
    std::vector<OutflowEvent> out;
    out.reserve(m);
    for (uint32_t k = 0; k < m; ++k) {
      const bool finite = std::isfinite(x[k]) && std::isfinite(y[k]) && std::isfinite(z[k]) && std::isfinite(v[k].x) &&
                          std::isfinite(v[k].y) && std::isfinite(v[k].z) && std::isfinite(r[k]);
      const bool mass = kind[k] == uint8_t(Kind::fluid) || kind[k] == uint8_t(Kind::bed);
      OutflowEvent e{time_, id[k], kind[k], mat[k], grp[k], {x[k], y[k], z[k]}, v[k], OutflowReason::off_terrain};
      bool may_leave = false;
      if (finite && mass) {
        // The face from the key pass's own cell arithmetic (-1: the min face, n: the max face), so
        // that the two never disagree at a face.
        const int cell[3] = {GridView::axis_cell(x[k], g.ox, g.cx, g.nx), GridView::axis_cell(y[k], g.oy, g.cy, g.ny),
                             GridView::axis_cell(z[k], g.oz, g.cz, g.nz)};
        const int ncell[3] = {g.nx, g.ny, g.nz};
        int face = -1;
        for (int ax = 0; ax < 3 && face < 0; ++ax) {
          if (cell[ax] < 0) face = 2 * ax;
          else if (cell[ax] >= ncell[ax]) face = 2 * ax + 1;
        }
        if (face >= 0) {
          e.reason = OutflowReason(face);
          may_leave = scene_.domain.outflow[size_t(face)];
        } else if (!floor_host_.empty()) {
          const float f = floor_host_[size_t(cell[1]) * size_t(g.nx) + size_t(cell[0])];
          e.reason = std::isnan(f) ? OutflowReason::off_terrain : OutflowReason::below_terrain;
          may_leave = true;
        }
      }
      if (!may_leave) throw SimulationError(describe_particle(id[k], kind[k], {x[k], y[k], z[k]}, v[k], r[k], finite));
      out.push_back(e);
    }
    outflow_.insert(outflow_.end(), out.begin(), out.end());
  }

  // Inlets: the slabs due by now join at the tail as buffer particles (moving boundary, the inlet's
  // motion slot); those that reached their section turn fluid and count as fed.
  void feed() {
    if (inflow_.empty()) return;
    std::vector<Vec3d> pos;
    std::vector<float> rho;
    std::vector<uint32_t> ids;
    std::vector<uint8_t> grp, mat;
    std::vector<Vec3f> vel;
    for (; next_slab_ < inflow_.slabs.size() && inflow_.slabs[next_slab_].t_emit <= time_; ++next_slab_) {
      const InflowSlab& sl = inflow_.slabs[next_slab_];
      const InletPlan& ip = inflow_.inlets[sl.inlet];
      slab_particles(inflow_, sl, time_, pos, rho);
      for (uint32_t k = 0; k < sl.count; ++k) {
        ids.push_back(inflow_id0_ + sl.offset + k);
        grp.push_back(ip.group);
        mat.push_back(ip.material);
        vel.push_back(ip.velocity);
      }
    }
    if (const uint32_t m = uint32_t(pos.size()); m > 0) {
      if (size_t(n_) + m > cap_)
        throw SimulationError("stopped at t = " + std::to_string(time_) + " s: the inlets have fed what the buffers hold "
                              "(sized for the scene's time.end = " + std::to_string(scene_.t_end) + " s); run to time.end at most");
      std::vector<double> c(m);
      for (int a = 0; a < 3; ++a) {
        for (uint32_t i = 0; i < m; ++i) c[i] = component(pos[i], a);
        B::upload((a == 0 ? x_ : a == 1 ? y_ : z_).data() + n_, c.data(), m);
      }
      B::upload(vel_.data() + n_, vel.data(), m);
      B::upload(rho_.data() + n_, rho.data(), m);
      B::upload(id_.data() + n_, ids.data(), m);
      std::vector<uint8_t> kind(m, uint8_t(Kind::boundary_moving));
      B::upload(kind_.data() + n_, kind.data(), m);
      B::upload(group_.data() + n_, grp.data(), m);
      if (!material_.empty()) B::upload(material_.data() + n_, mat.data(), m);
      if (!deposit_.empty()) B::for_each(m, FillPass<uint8_t>{deposit_.data() + n_, 0});
      if (!stress_.empty()) B::for_each(m, FillPass<sph::Sym3>{stress_.data() + n_, sph::Sym3{0, 0, 0, 0, 0, 0}});
      if (!pw_.empty()) B::for_each(m, FillPass<float>{pw_.data() + n_, 0.0f});
      if (scene_.integrator.kind == IntegratorKind::verlet) {
        B::copy(vel_m1_.data() + n_, vel_.data() + n_, m);
        B::copy(rho_m1_.data() + n_, rho_.data() + n_, m);
      }
      n_ += m;
      id_end_ = std::max(id_end_, ids.back() + 1);
    }
    const sph::Tait buffer = sph::Tait::make(inflow_.rho_buffer, float(d_.c0), float(scene_.eos.gamma));
    for (size_t k = first_open_; k < next_slab_; ++k) {
      const InflowSlab& sl = inflow_.slabs[k];
      if (crossed_[k] || sl.t_cross > time_) continue;
      crossed_[k] = 1;
      const InletPlan& ip = inflow_.inlets[sl.inlet];
      const uint32_t lo = inflow_id0_ + sl.offset;
      const sph::Tait fluid = sph::Tait::make(ip.rho_fluid, float(d_.c0), float(scene_.eos.gamma));
      B::for_each(n_, InflowConvertPass{kind_.data(), group_.data(), rho_.data(), id_.data(), lo, lo + sl.count, buffer, fluid});
      if (!pw_.empty())
        B::for_each(n_, PoreStartPass{kind_.data(), material_.data(), rho_.data(), rheo_view(), pore_view(), id_.data(), lo, lo + sl.count});
      inflow_volume_[ip.material] += sl.count * inflow_.particle_volume;
    }
    while (first_open_ < next_slab_ && crossed_[first_open_]) ++first_open_;
  }

  // The terrain under each (ix, iy) grid column: the lowest fixed boundary particle's z, NaN where
  // the column holds none (off the terrain).
  void make_terrain_floor(const ParticleSet& ps) {
    const GridView g = gview();
    floor_host_.assign(size_t(g.nx) * size_t(g.ny), std::numeric_limits<float>::quiet_NaN());
    for (size_t i = 0; i < ps.size(); ++i) {
      if (ps.kind[i] != uint8_t(Kind::boundary_fixed)) continue;
      const int ix = GridView::axis_cell(ps.pos[i].x, g.ox, g.cx, g.nx), iy = GridView::axis_cell(ps.pos[i].y, g.oy, g.cy, g.ny);
      if (ix < 0 || ix >= g.nx || iy < 0 || iy >= g.ny) continue;
      float& f = floor_host_[size_t(iy) * size_t(g.nx) + size_t(ix)];
      const float z = float(ps.pos[i].z);
      if (std::isnan(f) || z < f) f = z;
    }
    floor_.resize(floor_host_.size());
    B::upload(floor_.data(), floor_host_.data(), floor_host_.size());
  }

  bool activity() const override { return activity_; }
  size_t awake() override {
    if (!activity_ || !cells_.near()) return n_;
    return cells_.awake(gview(), kind_.data(), n_, backend_);
  }

  CellIndexReport cell_index() const override {
    CellIndexReport r;
    r.cells = cells_.cells();
    r.columns = size_t(d_.ncell[0]) * size_t(d_.ncell[1]);
    r.bytes = cells_.bytes();
    r.dense_cells = double(r.columns) * double(d_.ncell[2]);
    r.dense_bytes = 4.0 * (r.dense_cells + 1);
    return r;
  }

  std::vector<OutflowEvent> take_outflow() override {
    std::vector<OutflowEvent> e;
    e.swap(outflow_);
    return e;
  }
  void reorder_all() {
    reorder(x_); reorder(y_); reorder(z_); reorder(vel_); reorder(rho_); reorder(id_);
    reorder(kind_); reorder(group_);
    if (!material_.empty()) reorder(material_);
    if (!deposit_.empty()) reorder(deposit_);
    if (!stress_.empty()) {  // 24 bytes: in two halves through the 12-byte scratch
      static_assert(sizeof(sph::Sym3) == 6 * sizeof(float));
      float* f = reinterpret_cast<float*>(stress_.data());
      float* t = reinterpret_cast<float*>(tmp_.data());
      for (int k = 0; k < 2; ++k) {
        B::for_each(n_, GatherSym3HalfPass{t, f, perm_.data(), k});
        B::for_each(n_, PutSym3HalfPass{f, t, k});
      }
    }
    if (scene_.integrator.kind == IntegratorKind::verlet) { reorder(vel_m1_); reorder(rho_m1_); }
    if (!pw_.empty()) reorder(pw_);
  }

  void build_cells() {
    cells_.build(key_.data(), n_);
    if (activity_) cells_.mark_near(pview(), gview(), key_.data(), n_);
  }

  void compute_forces() {
    dispatch_physics(scene_, [this](auto k, auto v, auto d, auto r) {
      this->template forces_impl<typename decltype(k)::type, decltype(v)::value, decltype(d)::value,
                                 decltype(r)::value>();
    });
  }

  CapShare viscosity_cap() override {
    if (mu_.empty() || material_.empty()) return {};
    CapCountOf f{mu_.data(), kind_.data(), material_.data(), deposit_.empty() ? nullptr : deposit_.data(), {}, {}};
    bool any = false;
    for (size_t m = 0; m < scene_.materials.size(); ++m) {
      f.mu_max[m] = rv_.mat[m].mu_max;
      f.counted[m] = scene_.materials[m].viscoplastic();
      any = any || f.counted[m];
    }
    if (!any) return {};
    const CapCount c = backend_.reduce(n_, CapCount{0u, 0u}, f, CapCountSum{});
    return {c.moving, c.capped};
  }

  double next_dt() {
    const auto& ic = scene_.integrator;
    if (ic.dt_fixed > 0) return ic.dt_fixed;
    const DtSignal sig = backend_.reduce(
        n_, DtSignal{0.0f, 0.0f, 0.0f},
        DtSignalOf{fout(), mu_.empty() ? nullptr : mu_.data(), rho_.data(), kind_.data()}, DtSignalMax{});
    const double h = d_.h;
    const double dt_f = sig.amax > 0 ? std::sqrt(h / sig.amax) : 1e30;
    const double dt_cv = h / (c_signal_ + sig.vmax);
    double dt = ic.cfl * std::min(dt_f, dt_cv);
    const bool viscous = scene_.viscosity.kind != ViscosityKind::artificial && scene_.viscosity.nu > 0;
    if (scene_.rheology_enabled()) {
      // Implicit viscosity: no viscous limit (backward Euler is stable at any dt).
      if (sig.numax > 0 && !scene_.viscosity.implicit) dt = std::min(dt, ic.viscous_dt_coef * h * h / sig.numax);
    } else if (viscous) {
      dt = std::min(dt, ic.viscous_dt_coef * h * h / scene_.viscosity.nu);
    }
    // Pore-pressure diffusion: sub-stepped up to pore_water.max_substeps, then it limits the step.
    if (!pw_.empty()) dt = std::min(dt, double(scene_.pore_water.max_substeps) * pore_dt_);
    if (!(dt >= ic.dt_min)) {
      std::ostringstream os;
      os << "time step collapsed at t = " << time_ << " s (step " << steps_ << "): dt = " << dt
         << " s is below integrator.dt_min = " << ic.dt_min << " s; largest fluid acceleration "
         << sig.amax << " m/s2 (force limit " << dt_f << " s), largest viscous signal "
         << sig.vmax << " m/s (acoustic limit " << dt_cv << " s)";
      if (scene_.rheology_enabled())
        os << ", largest effective kinematic viscosity " << sig.numax
           << " m2/s (lower the materials' mu_max to raise the viscous limit)";
      throw SimulationError(os.str());
    }
    return dt;
  }

  StepParams step_params(double dt) const {
    StepParams sp{};
    sp.dt = dt;
    sp.rho0 = float(scene_.eos.rho0);
    sp.g = gview();
    for (size_t m = 0; m < scene_.motions.size() && m < size_t(kMaxMotions); ++m) {
      const Motion& mo = scene_.motions[m];
      const double tm = time_ + 0.5 * dt;
      sp.motion_vel[m] = (tm >= mo.t_start && tm < mo.t_end) ? to_float(mo.velocity) : Vec3f{0, 0, 0};
    }
    for (const InletPlan& ip : inflow_.inlets) sp.motion_vel[ip.group] = ip.velocity;  // a buffer never stops
    return sp;
  }

  std::string describe_bad_particle() const {
    ParticleSet s;
    download(s);
    const Vec3d lo = d_.domain_min, hi = d_.domain_max;
    for (size_t i = 0; i < s.size(); ++i) {
      const Vec3d p = s.pos[i];
      const Vec3f v = s.vel[i];
      const bool finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) &&
                          std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) &&
                          std::isfinite(s.rho[i]);
      const bool inside = p.x >= lo.x && p.x < hi.x && p.y >= lo.y && p.y < hi.y && p.z >= lo.z && p.z < hi.z;
      if (finite && inside) continue;
      return describe_particle(s.id[i], s.kind[i], p, v, s.rho[i], finite);
    }
    return "stopped: a particle left the domain (not found on download)";
  }
  std::string describe_particle(uint32_t id, uint8_t kind, Vec3d p, Vec3f v, float rho, bool finite) const {
    const Vec3d lo = d_.domain_min, hi = d_.domain_max;
    std::ostringstream os;
    os << "stopped at t = " << time_ << " s (step " << steps_ << "): particle " << id
       << " (" << (kind == 0 ? "fluid" : kind == uint8_t(Kind::bed) ? "bed" : "boundary") << ") "
       << (finite ? "left the domain" : "has a non-finite state (NaN/Inf)") << " at ("
       << p.x << ", " << p.y << ", " << p.z << ") m with velocity (" << v.x << ", " << v.y
       << ", " << v.z << ") m/s and density " << rho << " kg/m3; domain is ("
       << lo.x << ", " << lo.y << ", " << lo.z << ") .. (" << hi.x << ", " << hi.y << ", "
       << hi.z << ") m";
    if (finite) os << " (enlarge domain.min/max if the flow may go there, or let it out: domain.outflow)";
    else os << " (try a smaller integrator.cfl or more viscosity)";
    return os.str();
  }

  SceneConfig scene_;
  Derived d_;
  uint32_t id_end_ = 0;  // one past the largest id (ids stay unique as particles leave)
  InflowPlan inflow_;                  // inlets: what they feed, when and where
  uint32_t inflow_id0_ = 0;            // the first id the inlets hand out
  size_t next_slab_ = 0;               // slabs emitted: [0, next_slab_)
  size_t first_open_ = 0;              // the first emitted slab not yet at its section
  std::vector<uint8_t> crossed_;       // per slab: turned fluid
  std::vector<double> inflow_volume_;  // per material: fed across the sections
  uint32_t cap_ = 0;                   // the buffers' particles: n_ and what the inlets will feed
  bool activity_ = false;  // neighbours.activity, resolved (auto: most particles fixed boundary)
  std::vector<OutflowEvent> outflow_;  // taken out since the last take_outflow()
  std::vector<float> floor_host_;      // terrain outflow: the floor per grid column, as floor_
  Buf<float> floor_;
  RunConstants run_;  // what every snapshot carries for the products
  Device dev_;
  uint32_t n_;
  B backend_;
  ForceParams fp_{};
  double time_ = 0, dt_ = 0;
  long steps_ = 0;
  bool profile_ = false;
  bool fresh_start_ = true;
  PhaseTimes times_;

  Buf<double> x_, y_, z_;
  Buf<Vec3f> vel_;
  Buf<float> rho_;
  Buf<uint32_t> id_;
  Buf<uint8_t> kind_, group_;
  Buf<uint8_t> material_;  // rheology
  Buf<float> mu_;          // rheology: effective viscosity
  Buf<uint8_t> yield_;     // erodible beds, deposition: yield test result of the step
  Buf<uint8_t> deposit_;   // deposition state (persistent, reordered with the particles)
  RheoView rv_{};
  Buf<Vec3f> acc_;
  Buf<float> drho_, vsig_;
  Buf<uint32_t> key_, perm_;
  CellIndex<B> cells_;
  Buf<uint32_t> tmp_;  // reorder scratch, 12 bytes per particle
  Buf<Vec3f> vel_m1_;  // verlet
  Buf<float> rho_m1_;
  Buf<Vec3f> vel0_;  // symplectic
  Buf<float> rho0_;
  Buf<sph::Sym3> tau_;  // sps
  Buf<Vec3f> wall_vel_;  // viscosity.wall_velocity extrapolated: the walls' viscous velocity
  Buf<sph::Sym3> stress_;  // elastoplastic materials: deviatoric stress (persistent, reordered)
  float stress_dt_ = 0.0f;
  Buf<Vec3f> imp_r_, imp_d_, imp_q_;  // viscosity.implicit: CG residual, direction, product
  Buf<float> imp_diag_;               // and the preconditioner
  ImplicitReport implicit_;
  Buf<float> pw_, pw_rate_;  // materials[].pore_pressure: p_w (persistent, reordered) and its rate
  PoreView pore_{};
  double pore_dt_ = 0.0;      // the explicit diffusion sub-step's limit (s)
  PoreRelaxReport relax_;     // the drained start
  double c_signal_ = 0.0;  // the acoustic limit's wave speed
};

}  // namespace sekiryu::detail

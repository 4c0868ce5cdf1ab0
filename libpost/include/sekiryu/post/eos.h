#pragma once
// The run's equation of state, kernel and material constants as post-processing needs them
// (docs/products.md, "Pressure"): snapshots hold density, not pressure; the constants come from
// the snapshot's run constants (SnapshotMeta::run), or for older snapshots from the scene.
// Host-only; the formulas are the solver's (libsim/physics), evaluated in double.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sekiryu/sim/particles.h"
#include "sekiryu/sim/scene.h"

namespace sekiryu::post {

// Tait p = B((rho/rho0)^gamma - 1), B = rho0 c0^2 / gamma, with rho0 per material as the
// solver has it (libsim engine: each material's Tait EOS and mass rho0 dp^dim), and the pore
// pressure of a saturated mixture (thesis 3.16): p_w = p rho_w / rho_sat, p' = p - p_w.
struct GaugeEos {
  GaugeEos() = default;
  GaugeEos(double c0_m_s, double gamma_ = 7.0) : c0(c0_m_s), gamma(gamma_) {}  // one phase
  double c0 = 0;       // m/s, > 0 (Derived::c0 of the run)
  double gamma = 7.0;  // the scene's eos.gamma
  // Per material index (the scene's `materials:` list); empty: one phase with the snapshot's rho0.
  std::vector<double> material_rho0;  // kg/m3
  std::vector<double> pore_ratio;     // rho_w / rho_sat for saturated materials, 0 for dry ones
  double gravity = 9.81;              // m/s2, |g| of the scene
  KernelKind kernel = KernelKind::wendland;  // the run's kernel (gauges interpolate with it)

  // Reference density of material `mat` (the snapshot's rho0 without materials).
  double rho0_of(uint8_t mat, double snapshot_rho0) const {
    return mat < material_rho0.size() ? material_rho0[mat] : snapshot_rho0;
  }
  double pore_ratio_of(uint8_t mat) const { return mat < pore_ratio.size() ? pore_ratio[mat] : 0.0; }
  // Particle mass: rho0 of its material x dp^dim (the snapshot's uniform mass without materials).
  double mass_of(uint8_t mat, const SnapshotMeta& m) const {
    if (mat >= material_rho0.size() || material_rho0[mat] == m.rho0) return m.mass;
    return m.mass * material_rho0[mat] / m.rho0;
  }
};
using RunEos = GaugeEos;

double tait_pressure(double rho, double rho0, const GaugeEos& eos);
// Pressure of particle i of `p` (its material's rho0).
double particle_pressure(const ParticleSet& p, size_t i, const SnapshotMeta& m, const GaugeEos& eos);

// c0 derived as the solver does (`derive` on the first snapshot's particles), gamma, gravity
// and the materials of a scene. Throws InputError when c0 cannot be derived.
GaugeEos eos_from_scene(const SceneConfig& scene, const ParticleSet& first_snapshot);
// The same from the snapshot's run constants; empty for a snapshot written without them.
std::optional<GaugeEos> eos_from_meta(const SnapshotMeta& meta);

}  // namespace sekiryu::post

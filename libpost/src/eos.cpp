// The run's EOS and material constants for post-processing (post/eos.h).
#include "sekiryu/post/eos.h"

#include <cmath>

#include "sekiryu/sim/engine.h"  // derive
#include "sekiryu/sim/scene.h"

namespace sekiryu::post {

double tait_pressure(double rho, double rho0, const GaugeEos& eos) {
  const double b = rho0 * eos.c0 * eos.c0 / eos.gamma;
  return b * (std::pow(rho / rho0, eos.gamma) - 1.0);
}

double particle_pressure(const ParticleSet& p, size_t i, const SnapshotMeta& m, const GaugeEos& eos) {
  return tait_pressure(p.rho[i], eos.rho0_of(p.material[i], m.rho0), eos);
}

GaugeEos eos_from_scene(const SceneConfig& scene, const ParticleSet& first) {
  const Derived d = derive(scene, first);
  GaugeEos e;
  e.c0 = d.c0;
  e.gamma = scene.eos.gamma;
  e.gravity = std::sqrt(norm2(scene.gravity));
  for (const Material& m : scene.materials) {
    e.material_rho0.push_back(m.rho0);
    e.pore_ratio.push_back(m.saturated ? m.pore_fluid_rho0 / m.rho0 : 0.0);
  }
  return e;
}

}  // namespace sekiryu::post

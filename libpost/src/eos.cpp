// The run's EOS and material constants for post-processing (post/eos.h).
#include "sekiryu/post/eos.h"

#include <cmath>

#include "sekiryu/sim/engine.h"  // derive
#include "sekiryu/sim/scene.h"
#include "sph/eos.h"

namespace sekiryu::post {

double tait_pressure(double rho, double rho0, const GaugeEos& eos) {
  return sph::TaitT<double>::make(rho0, eos.c0, eos.gamma).pressure(rho);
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
  e.kernel = scene.kernel.kind;
  for (const Material& m : scene.materials) {
    e.material_rho0.push_back(m.rho0);
    e.pore_ratio.push_back(m.saturated ? m.pore_fluid_rho0 / m.rho0 : 0.0);
  }
  return e;
}

std::optional<GaugeEos> eos_from_meta(const SnapshotMeta& meta) {
  const RunConstants& r = meta.run;
  if (!r.present) return std::nullopt;
  GaugeEos e;
  e.c0 = r.c0;
  e.gamma = r.gamma;
  e.gravity = std::sqrt(norm2(r.gravity));
  if (r.kernel == name_of(KernelKind::cubic)) e.kernel = KernelKind::cubic;
  else if (r.kernel == name_of(KernelKind::wendland)) e.kernel = KernelKind::wendland;
  else throw InputError("snapshot run constants: kernel '" + r.kernel + "' (valid: wendland, cubic)");
  for (const MaterialConstants& m : r.materials) {
    e.material_rho0.push_back(m.rho0);
    e.pore_ratio.push_back(m.pore_ratio);
  }
  return e;
}

}  // namespace sekiryu::post

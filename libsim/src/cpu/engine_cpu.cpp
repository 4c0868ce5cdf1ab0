// The OpenMP instantiation of the generic engine.
#include "../engine/backend_cpu.h"
#include "../engine/engine_impl.h"
#include "../engine/factory.h"

namespace sekiryu::detail {

std::unique_ptr<Engine> make_engine_cpu(const SceneConfig& s, const ParticleSet& p) {
  return std::make_unique<EngineT<CpuBackend>>(s, p, Device::cpu);
}

}  // namespace sekiryu::detail

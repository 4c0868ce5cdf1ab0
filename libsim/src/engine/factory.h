#pragma once
#include <memory>
#include <string>

#include "sekiryu/sim/engine.h"

namespace sekiryu {
// c0 = eos.c0, or zeta sqrt(|g| h_ref) with h_ref defaulting to the fluid's height.
double sound_speed(const SceneConfig& s, double fluid_zmin, double fluid_zmax);
}

namespace sekiryu::detail {
std::unique_ptr<Engine> make_engine_cpu(const SceneConfig& s, const ParticleSet& p);
#ifdef SEKIRYU_HAVE_CUDA
std::unique_ptr<Engine> make_engine_cuda(const SceneConfig& s, const ParticleSet& p);
int cuda_device_count();
std::string cuda_name();
#endif
}  // namespace sekiryu::detail

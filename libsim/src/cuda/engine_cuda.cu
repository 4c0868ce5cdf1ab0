// The CUDA instantiation of the generic engine: the same passes as the CPU build.
#include "backend_cuda.cuh"
#include "../engine/engine_impl.h"
#include "../engine/factory.h"

namespace sekiryu::detail {

std::unique_ptr<Engine> make_engine_cuda(const SceneConfig& s, const ParticleSet& p) {
  return std::make_unique<EngineT<CudaBackend>>(s, p, Device::cuda);
}

int cuda_device_count() {
  int n = 0;
  if (cudaGetDeviceCount(&n) != cudaSuccess) {
    cudaGetLastError();  // clear the sticky "no device" error
    return 0;
  }
  return n;
}

std::string cuda_name() {
  cudaDeviceProp prop{};
  if (cudaGetDeviceProperties(&prop, 0) != cudaSuccess) return {};
  return prop.name;
}

}  // namespace sekiryu::detail

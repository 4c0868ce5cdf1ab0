#pragma once
// Command-line flags of the test binaries that take them (gpu_tests, terrain_tests; tests/support/
// test_main.cpp parses them after GoogleTest has taken its own):
//   --cpu-reference=DIR  gpu_tests: CPU halves of the CPU-vs-CUDA tests read from DIR where there,
//                        else run and written there (tests/gpu/test_cpu_vs_cuda.cpp)
//   --regenerate-demo    terrain_tests: DemoCatchment.CommittedFilesAreTheGenerators rewrites
//                        data/demo-catchment before comparing
#include <string>

namespace sekiryu::test {

struct Flags {
  std::string cpu_reference;
  bool regenerate_demo = false;
};
Flags& flags();

}  // namespace sekiryu::test

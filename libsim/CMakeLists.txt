# The physics: every formula once, as SK_HD functions (host and device), header-only. The
# solver, libterrain, libpost and the tests link it so that none writes a formula again.
add_library(sekiryu_physics INTERFACE)
target_include_directories(sekiryu_physics INTERFACE physics include)

add_library(sekiryu_sim
  src/host/scene_yaml.cpp
  src/host/scene_gauges.cpp
  src/host/scene_schema.cpp
  src/host/scene_write.cpp
  src/host/geometry.cpp
  src/host/engine_factory.cpp
  src/host/inflow.cpp
  src/host/snapshot_io.cpp
  src/host/run.cpp
  src/host/cases.cpp
  src/host/bench.cpp
  src/cpu/engine_cpu.cpp)
target_include_directories(sekiryu_sim PUBLIC include PRIVATE src)
# The built-in cases' material sets (cases.cpp), as files under data/materials/.
sekiryu_embed_text(sekiryu_sim sekiryu kErosionDambreakMaterials ${PROJECT_SOURCE_DIR}/data/materials/erosion-dambreak.yaml)
sekiryu_embed_text(sekiryu_sim sekiryu kGranularDambreakMaterials ${PROJECT_SOURCE_DIR}/data/materials/granular-dambreak.yaml)
target_link_libraries(sekiryu_sim
  PUBLIC sekiryu_warnings
  PRIVATE sekiryu_physics OpenMP::OpenMP_CXX yaml-cpp ${HDF5_C_LIBRARIES})
target_include_directories(sekiryu_sim PRIVATE ${HDF5_C_INCLUDE_DIRS})
# Fast float math in the particle loops is not wanted: results must match between backends.
if(SEKIRYU_CUDA)
  target_sources(sekiryu_sim PRIVATE src/cuda/engine_cuda.cu)
  target_compile_definitions(sekiryu_sim PUBLIC SEKIRYU_HAVE_CUDA=1)
  target_compile_options(sekiryu_sim PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -Xcompiler=-Wall -lineinfo>)
  set_target_properties(sekiryu_sim PROPERTIES CUDA_RUNTIME_LIBRARY Static)
  target_link_libraries(sekiryu_sim PRIVATE CUDA::cudart_static)
endif()

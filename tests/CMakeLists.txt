find_package(GTest REQUIRED)
include(GoogleTest)

# Scenes and runs shared by the tests and the measurement runner (tools/measure): the tests run
# them at fixed resolutions, the runner sweeps them.
add_library(sekiryu_test_cases STATIC cases/rheology_cases.cpp cases/post_cases.cpp)
target_link_libraries(sekiryu_test_cases PUBLIC sekiryu_sim sekiryu_post sekiryu_physics sekiryu_warnings)
target_include_directories(sekiryu_test_cases PUBLIC ${PROJECT_SOURCE_DIR}/libsim/src ${PROJECT_SOURCE_DIR}/tests)

# One executable per tier; ctest sees every test case. FLAGS_MAIN: the binary takes flags of its
# own (support/test_flags.h) through support/test_main.cpp instead of gtest_main.
function(sekiryu_test name)
  cmake_parse_arguments(T "FLAGS_MAIN" "" "" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE sekiryu_sim sekiryu_post sekiryu_physics sekiryu_warnings)
  if(T_FLAGS_MAIN)
    target_sources(${name} PRIVATE support/test_main.cpp)
    target_link_libraries(${name} PRIVATE GTest::gtest)
  else()
    target_link_libraries(${name} PRIVATE GTest::gtest_main)
  endif()
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/libsim/src ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE SEKIRYU_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/tests/reference"
                                             SEKIRYU_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                             SEKIRYU_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
  # Sanitizer builds run fewer steps where a test says so (test::quick()).
  if(SEKIRYU_SANITIZE)
    target_compile_definitions(${name} PRIVATE SEKIRYU_TEST_QUICK=1)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800)
endfunction()

sekiryu_test(unit_tests unit/test_scene.cpp unit/test_scene_schema.cpp unit/test_snapshot_io.cpp unit/test_vtk_writer.cpp
                        unit/test_engine_modes.cpp unit/test_run_errors.cpp unit/test_particles_file.cpp
                        unit/test_gauges.cpp unit/test_outflow.cpp unit/test_cell_index.cpp
                        unit/test_activity.cpp unit/test_inflow.cpp)
target_include_directories(unit_tests PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(unit_tests PRIVATE ${HDF5_C_LIBRARIES} sekiryu_test_cases)
sekiryu_test(kernel_tests unit/test_kernels.cpp unit/test_neighbours.cpp unit/test_rheology_laws.cpp
                          unit/test_pore_laplacian.cpp)
target_link_libraries(kernel_tests PRIVATE OpenMP::OpenMP_CXX)  # the neighbour test runs the CPU backend's loops
sekiryu_test(validation_tests validation/test_hydrostatic.cpp validation/test_dambreak2d.cpp
                              validation/test_poiseuille.cpp validation/test_precision.cpp
                              validation/test_rheology.cpp validation/test_implicit_viscosity.cpp
                              validation/test_pore_pressure.cpp)
target_link_libraries(validation_tests PRIVATE sekiryu_test_cases)
sekiryu_test(gpu_tests gpu/test_cpu_vs_cuda.cpp FLAGS_MAIN)

# Terrain and post-processing tests: every .cpp in their folder.
file(GLOB SEKIRYU_TERRAIN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/terrain/*.cpp)
if(SEKIRYU_GEO AND SEKIRYU_TERRAIN_TESTS)
  sekiryu_test(terrain_tests ${SEKIRYU_TERRAIN_TESTS} FLAGS_MAIN)
  target_link_libraries(terrain_tests PRIVATE sekiryu_terrain GDAL::GDAL)
endif()
file(GLOB SEKIRYU_POST_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/post/*.cpp)
if(SEKIRYU_GEO AND SEKIRYU_POST_TESTS)
  sekiryu_test(post_tests ${SEKIRYU_POST_TESTS})
  target_link_libraries(post_tests PRIVATE GDAL::GDAL)
endif()

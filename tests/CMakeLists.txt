find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per tier; ctest sees every test case.
function(sekiryu_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE sekiryu_sim sekiryu_post sekiryu_physics sekiryu_warnings GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/libsim/src ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE SEKIRYU_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/tests/reference"
                                             SEKIRYU_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                             SEKIRYU_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800)
endfunction()

sekiryu_test(unit_tests unit/test_scene.cpp unit/test_scene_schema.cpp unit/test_snapshot_io.cpp unit/test_vtk_writer.cpp
                        unit/test_engine_modes.cpp unit/test_run_errors.cpp unit/test_particles_file.cpp
                        unit/test_gauges.cpp)
target_include_directories(unit_tests PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(unit_tests PRIVATE ${HDF5_C_LIBRARIES})
sekiryu_test(kernel_tests unit/test_kernels.cpp unit/test_neighbours.cpp unit/test_rheology_laws.cpp)
sekiryu_test(validation_tests validation/test_hydrostatic.cpp validation/test_dambreak2d.cpp
                              validation/test_poiseuille.cpp validation/test_precision.cpp
                              validation/test_rheology.cpp)
sekiryu_test(gpu_tests gpu/test_cpu_vs_cuda.cpp)

# Terrain and post-processing tests: every .cpp in their folder.
file(GLOB SEKIRYU_TERRAIN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/terrain/*.cpp)
if(SEKIRYU_GEO AND SEKIRYU_TERRAIN_TESTS)
  sekiryu_test(terrain_tests ${SEKIRYU_TERRAIN_TESTS})
  target_link_libraries(terrain_tests PRIVATE sekiryu_terrain GDAL::GDAL)
endif()
file(GLOB SEKIRYU_POST_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/post/*.cpp)
if(SEKIRYU_GEO AND SEKIRYU_POST_TESTS)
  sekiryu_test(post_tests ${SEKIRYU_POST_TESTS})
  target_link_libraries(post_tests PRIVATE GDAL::GDAL)
endif()

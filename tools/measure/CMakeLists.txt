# The measurement runner (README.md): built with the tests, not registered with ctest.
add_executable(sekiryu_measure sekiryu_measure.cpp)
target_link_libraries(sekiryu_measure PRIVATE sekiryu_test_cases sekiryu_warnings nlohmann_json::nlohmann_json yaml-cpp)
# The flume's centre line (header only, no GDAL): the GPU machine builds without libterrain.
target_include_directories(sekiryu_measure PRIVATE ${PROJECT_SOURCE_DIR}/libterrain/include)

# libterrain: DTMs and polygons (GDAL/OGR) to particle models and scenes.
file(GLOB SEKIRYU_TERRAIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sekiryu_terrain ${SEKIRYU_TERRAIN_SOURCES})
target_include_directories(sekiryu_terrain PUBLIC include)
target_link_libraries(sekiryu_terrain PUBLIC sekiryu_sim sekiryu_warnings PRIVATE sekiryu_physics GDAL::GDAL nlohmann_json::nlohmann_json yaml-cpp)
# Built-in material sets: files under data/materials/, compiled in so that the binary needs no
# data folder at run time.
set(SEKIRYU_FLUME_MATERIALS ${PROJECT_SOURCE_DIR}/data/materials/usgs-flume.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SEKIRYU_FLUME_MATERIALS})
file(READ ${SEKIRYU_FLUME_MATERIALS} SEKIRYU_FLUME_MATERIALS_TEXT)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/builtin_materials.cpp CONTENT
"// Generated from data/materials/usgs-flume.yaml by libterrain/CMakeLists.txt.
namespace sekiryu::terrain {
extern const char* const kUsgsFlumeMaterials;
const char* const kUsgsFlumeMaterials = R\"sekiryu(@SEKIRYU_FLUME_MATERIALS_TEXT@)sekiryu\";
}
" @ONLY)
target_sources(sekiryu_terrain PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/builtin_materials.cpp)

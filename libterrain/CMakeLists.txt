# libterrain: DTMs and polygons (GDAL/OGR) to particle models and scenes.
file(GLOB SEKIRYU_TERRAIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sekiryu_terrain ${SEKIRYU_TERRAIN_SOURCES})
target_include_directories(sekiryu_terrain PUBLIC include)
target_link_libraries(sekiryu_terrain PUBLIC sekiryu_sim sekiryu_warnings PRIVATE sekiryu_physics GDAL::GDAL nlohmann_json::nlohmann_json yaml-cpp)
# Built-in material sets: files under data/materials/, compiled in (cmake/EmbedText.cmake).
sekiryu_embed_text(sekiryu_terrain sekiryu::terrain kUsgsFlumeMaterials ${PROJECT_SOURCE_DIR}/data/materials/usgs-flume.yaml)

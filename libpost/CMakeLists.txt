# libpost: products from snapshots. src/*.cpp needs no GDAL (VTK output); src/geo/*.cpp
# (rasters, extents) is built with SEKIRYU_GEO.
file(GLOB SEKIRYU_POST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sekiryu_post ${SEKIRYU_POST_SOURCES})
target_include_directories(sekiryu_post PUBLIC include)
target_link_libraries(sekiryu_post PUBLIC sekiryu_sim sekiryu_warnings PRIVATE nlohmann_json::nlohmann_json)
if(SEKIRYU_GEO)
  file(GLOB SEKIRYU_POST_GEO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/geo/*.cpp)
  if(SEKIRYU_POST_GEO_SOURCES)
    target_sources(sekiryu_post PRIVATE ${SEKIRYU_POST_GEO_SOURCES})
    target_link_libraries(sekiryu_post PRIVATE GDAL::GDAL)
  endif()
  target_compile_definitions(sekiryu_post PUBLIC SEKIRYU_HAVE_GEO=1)
endif()

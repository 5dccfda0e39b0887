find_package(Osmium REQUIRED)
add_library(nav_maps
  src/road_class.cpp
  src/polyline.cpp
  src/memory_road_network.cpp
  src/router.cpp
  src/osm_import.cpp
  src/pbf_check.cpp
  src/geopackage_writer.cpp
  src/geopackage_reader.cpp)
add_library(nav::maps ALIAS nav_maps)
target_include_directories(nav_maps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nav_maps PUBLIC nav::core PRIVATE SQLite::SQLite3 Osmium::Osmium)
nav_set_warnings(nav_maps)

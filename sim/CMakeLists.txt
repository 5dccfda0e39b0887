add_library(nav_sim
  src/sensor_models.cpp
  src/urban_drive.cpp
  src/drive_simulator.cpp
  src/road_drive.cpp
  src/drive_faults.cpp)
add_library(nav::sim ALIAS nav_sim)
target_include_directories(nav_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nav_sim PUBLIC nav::core nav::maps)
nav_set_warnings(nav_sim)

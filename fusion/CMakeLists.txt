add_library(nav_fusion
  src/heading_filter.cpp
  src/compass_disturbance.cpp
  src/position_filter.cpp
  src/engine.cpp
  src/map_aid.cpp
  src/turn_detector.cpp
  src/motion_history.cpp
  src/engine_state.cpp)
add_library(nav::fusion ALIAS nav_fusion)
target_include_directories(nav_fusion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nav_fusion PUBLIC nav::core nav::gps nav::mapmatch Eigen3::Eigen)
nav_set_warnings(nav_fusion)

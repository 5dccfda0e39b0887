add_library(nav_fusion
  src/models/compass_model.cpp
  src/models/heading_model.cpp
  src/models/road_tangent_model.cpp
  src/models/gps_position_model.cpp
  src/models/across_road_model.cpp
  src/models/position_offset_model.cpp
  src/models/zero_rate_model.cpp
  src/models/gps_speed_model.cpp
  src/process_model.cpp
  src/nav_filter.cpp
  src/nav_filter_health.cpp
  src/distance_check.cpp
  src/compass_disturbance.cpp
  src/compass_calibration.cpp
  src/compass_fit.cpp
  src/compass_aid.cpp
  src/gps_aid.cpp
  src/heading_alignment.cpp
  src/standstill.cpp
  src/sign_check.cpp
  src/road_heading_aid.cpp
  src/curve_heading_aid.cpp
  src/across_road_aid.cpp
  src/junction_turn_aid.cpp
  src/map_aid.cpp
  src/turn_detector.cpp
  src/motion_history.cpp
  src/engine.cpp
  src/engine_gps.cpp
  src/engine_map.cpp
  src/engine_output.cpp
  src/engine_state.cpp
  src/rts_smoother.cpp)
add_library(nav::fusion ALIAS nav_fusion)
target_include_directories(nav_fusion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nav_fusion PUBLIC nav::core nav::gps nav::mapmatch Eigen3::Eigen)
nav_set_warnings(nav_fusion)

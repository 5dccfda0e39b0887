add_library(nav_mapmatch src/hmm.cpp src/matcher.cpp src/online_matcher.cpp src/route_output.cpp
  src/route_eval.cpp)
add_library(nav::mapmatch ALIAS nav_mapmatch)
target_include_directories(nav_mapmatch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nav_mapmatch PUBLIC nav::maps nav::core)
nav_set_warnings(nav_mapmatch)

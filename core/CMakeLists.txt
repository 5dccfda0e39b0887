add_library(nav_core
  src/angles.cpp
  src/local_frame.cpp
  src/csv_line.cpp
  src/drive_log_reader.cpp
  src/drive_log_writer.cpp
  src/drive_log_summary.cpp
  src/plausibility.cpp
  src/drive_log_samples.cpp
  src/magnetic_declination.cpp
  src/track_score.cpp
  src/error_stats.cpp
  src/track_writer.cpp
  src/route_score.cpp
  src/output_file.cpp
  src/line_input.cpp
  src/track_reader.cpp
  src/key_value_file.cpp
  src/spooled_input.cpp)
add_library(nav::core ALIAS nav_core)
target_include_directories(nav_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(ZLIB REQUIRED)
target_link_libraries(nav_core PUBLIC GeographicLib::GeographicLib PRIVATE ZLIB::ZLIB)
nav_set_warnings(nav_core)
target_compile_definitions(nav_core PRIVATE NAV_MAGNETIC_DIR="${PROJECT_SOURCE_DIR}/data/magnetic")

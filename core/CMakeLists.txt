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
  src/spooled_input.cpp
  src/stop_request.cpp)
add_library(nav::core ALIAS nav_core)
target_include_directories(nav_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(ZLIB REQUIRED)
target_link_libraries(nav_core PUBLIC GeographicLib::GeographicLib PRIVATE ZLIB::ZLIB)
nav_set_warnings(nav_core)
# The World Magnetic Model: found relative to the program or library (magnetic_declination.hpp).
# The build tree gets a copy where the installed layout has it.
file(RELATIVE_PATH nav_magnetic_from_libdir "${CMAKE_INSTALL_FULL_LIBDIR}"
     "${CMAKE_INSTALL_FULL_DATADIR}/navigator/magnetic")
target_compile_definitions(nav_core PRIVATE NAV_MAGNETIC_FROM_LIBDIR="${nav_magnetic_from_libdir}")
file(COPY ${PROJECT_SOURCE_DIR}/data/magnetic/ DESTINATION ${PROJECT_BINARY_DIR}/share/navigator/magnetic
     FILES_MATCHING PATTERN "*.wmm*")
target_link_libraries(nav_core PRIVATE ${CMAKE_DL_LIBS})

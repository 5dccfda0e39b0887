# libFuzzer harnesses, one per reader (NAV_BUILD_FUZZERS=ON, clang; scripts/fuzz.sh builds,
# seeds and runs them). The whole project is compiled with the fuzzer's coverage
# instrumentation and the address and undefined-behaviour sanitizers.
function(nav_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} ${F_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  nav_set_warnings(fuzz_${name})
endfunction()

find_package(ZLIB REQUIRED)
nav_fuzzer(drive_log SOURCES fuzz_drive_log.cpp LIBS nav::core)
nav_fuzzer(drive_log_gzip SOURCES fuzz_drive_log_gzip.cpp LIBS nav::core ZLIB::ZLIB)
nav_fuzzer(nmea SOURCES fuzz_nmea.cpp LIBS nav::gps)
nav_fuzzer(gpx SOURCES fuzz_gpx.cpp LIBS nav::gps)
nav_fuzzer(trace SOURCES fuzz_trace.cpp LIBS nav::gps)
nav_fuzzer(track SOURCES fuzz_track.cpp LIBS nav::core)
nav_fuzzer(route_csv SOURCES fuzz_route_csv.cpp LIBS nav::core)
nav_fuzzer(state SOURCES fuzz_state.cpp LIBS nav::fusion)
nav_fuzzer(config
  SOURCES fuzz_config.cpp ${PROJECT_SOURCE_DIR}/jobs/run_options.cpp
          ${PROJECT_SOURCE_DIR}/jobs/args.cpp ${PROJECT_SOURCE_DIR}/jobs/map_area.cpp
  LIBS nav::fusion nav::maps)
target_include_directories(fuzz_config PRIVATE ${PROJECT_SOURCE_DIR}/jobs)
nav_fuzzer(geopackage SOURCES fuzz_geopackage.cpp LIBS nav::maps)
nav_fuzzer(osm_xml SOURCES fuzz_osm_xml.cpp LIBS nav::maps)
nav_fuzzer(osm_pbf SOURCES fuzz_osm_pbf.cpp LIBS nav::maps)

# The C ABI (navigator_c.cpp over the libraries) and gpsd's JSON as live reads it.
nav_fuzzer(capi SOURCES fuzz_capi.cpp ${PROJECT_SOURCE_DIR}/capi/src/navigator_c.cpp
  LIBS nav::fusion nav::maps)
target_include_directories(fuzz_capi PRIVATE ${PROJECT_SOURCE_DIR}/capi/include
                                             ${PROJECT_SOURCE_DIR}/capi/src)
nav_fuzzer(gpsd_json SOURCES fuzz_gpsd_json.cpp ${PROJECT_SOURCE_DIR}/apps/navigator/live_sources.cpp
  LIBS nav::core nav::gps nlohmann_json::nlohmann_json)
target_include_directories(fuzz_gpsd_json PRIVATE ${PROJECT_SOURCE_DIR}/apps/navigator
                                                  ${PROJECT_SOURCE_DIR}/jobs)

include(GoogleTest)

# nav_add_test(NAME SOURCES... LIBS ...): one GoogleTest binary, registered with ctest.
function(nav_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    NAV_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    NAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    NAV_NAVIGATOR_EXE="$<TARGET_FILE:navigator>")
  nav_set_warnings(${name})
  # The suite's build time is mostly the tests' own files: GoogleTest and JSON parsed once per
  # binary, and -O1 for the test code (the libraries it tests keep the build type's -O3).
  target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <nlohmann/json.hpp> <string>
                                            <vector> <cmath>)
  # (GCC 12 warns falsely of out-of-bounds std::string copies at -O1.)
  target_compile_options(${name} PRIVATE -O1 -Wno-array-bounds -Wno-stringop-overflow)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30)
endfunction()

nav_add_test(test_core
  SOURCES core/angles_test.cpp core/local_frame_test.cpp core/csv_line_test.cpp
          core/drive_log_test.cpp core/drive_log_summary_test.cpp core/output_file_test.cpp
          core/error_stats_test.cpp core/magnetic_path_test.cpp
  LIBS nav::core)

nav_add_test(test_gps SOURCES gps/fix_quality_test.cpp gps/nmea_stream_test.cpp LIBS nav::gps)

nav_add_test(test_cli SOURCES apps/cli_test.cpp apps/inspect_test.cpp apps/run_test.cpp apps/simulate_test.cpp apps/engine_acceptance_test.cpp
          apps/real_drive_test.cpp apps/hardening_test.cpp apps/fault_test.cpp apps/streams_test.cpp apps/live_test.cpp apps/export_test.cpp apps/json_summary_test.cpp apps/report_test.cpp apps/eval_every_test.cpp apps/wide_map_test.cpp apps/batch_test.cpp apps/fleet_test.cpp apps/map_area_test.cpp apps/ramps_test.cpp apps/independent_heading_test.cpp apps/fault_matrix_test.cpp apps/perturb_test.cpp apps/gps_faults_test.cpp apps/hardening2_test.cpp apps/mistakes_test.cpp apps/readme_figures_test.cpp
  LIBS nav::core nav::sim nav::maps)
add_dependencies(test_cli navigator embed_example navigator_shared)
target_compile_definitions(test_cli PRIVATE NAV_EMBED_EXAMPLE_EXE="$<TARGET_FILE:embed_example>")

nav_add_test(test_fusion_paper
  SOURCES fusion/heading_paper_test.cpp
  LIBS nav::fusion nav::sim)

nav_add_test(test_fusion
  SOURCES fusion/engine_test.cpp fusion/engine_map_test.cpp fusion/turn_detector_test.cpp
          fusion/models_test.cpp fusion/standstill_test.cpp fusion/compass_units_test.cpp
          fusion/fusion_units_test.cpp fusion/gps_checks_test.cpp fusion/map_aids_test.cpp fusion/car_park_test.cpp
          fusion/drive_session_test.cpp fusion/rts_smoother_test.cpp fusion/gps_aid_test.cpp
          fusion/aid_contract_test.cpp fusion/junction_turn_aid_test.cpp
          fusion/map_aid_test.cpp fusion/config_keys_test.cpp
  LIBS nav::fusion nav::sim)

nav_add_test(test_maps
  SOURCES maps/road_network_test.cpp maps/osm_import_test.cpp maps/map_hardening_test.cpp
          maps/gis_roundtrip_test.cpp maps/wide_frame_test.cpp
  LIBS nav::maps SQLite::SQLite3)

nav_add_test(test_mapmatch
  SOURCES mapmatch/matcher_test.cpp mapmatch/online_matcher_test.cpp mapmatch/hmm_model_test.cpp
          mapmatch/hmm_stepper_test.cpp mapmatch/stop_and_jump_test.cpp
          gps/trace_test.cpp
  LIBS nav::mapmatch nav::gps nav::maps)

# Its own binary: it replaces the global operator new to count allocations.
nav_add_test(test_engine_realtime SOURCES fusion/no_allocation_test.cpp
  LIBS nav::fusion nav::sim nav::maps)

nav_add_test(test_project SOURCES project/project_checks_test.cpp)

# The libFuzzer harnesses over their seed corpora plus 5 s of fuzzing each (scripts/test.sh
# builds them in build/fuzz with clang and makes the seeds first).
if(NAV_FUZZ_TESTS)
  foreach(target drive_log drive_log_gzip nmea gpx trace track route_csv state config geopackage
                 osm_xml osm_pbf capi gpsd_json)
    add_test(NAME Fuzz.${target}.SeedCorpusAndFiveSeconds
             COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh run ${target} 5)
    set_tests_properties(Fuzz.${target}.SeedCorpusAndFiveSeconds PROPERTIES TIMEOUT 120)
  endforeach()
endif()

# The C ABI: a replay program compiled as C99 (not C++), and the tests that compare it, the
# Python binding and `navigator run`.
enable_language(C)
add_executable(capi_replay_drive capi/replay_drive.c)
set_target_properties(capi_replay_drive PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                   C_EXTENSIONS OFF)
target_compile_options(capi_replay_drive PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(capi_replay_drive PRIVATE navigator::navigator m)
nav_add_test(test_capi SOURCES capi/capi_test.cpp capi/parity_test.cpp LIBS navigator::navigator)
add_dependencies(test_capi navigator capi_replay_drive)
# Python loading an AddressSanitizer-built libnavigator.so needs the runtime preloaded (and the
# interpreter's own allocations kept out of the leak check).
set(nav_python_env "")
if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE nav_libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
  # libstdc++ too: the runtime intercepts __cxa_throw only if it is there from the start (the
  # interpreter, a C program, loads it late with the library), else the first C++ throw aborts.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6
                  OUTPUT_VARIABLE nav_libstdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(nav_python_env "LD_PRELOAD='${nav_libasan} ${nav_libstdcxx}' ASAN_OPTIONS=detect_leaks=0 ")
endif()
target_compile_definitions(test_capi PRIVATE
  NAV_PYTHON_ENV="${nav_python_env}"
  NAV_CAPI_REPLAY_EXE="$<TARGET_FILE:capi_replay_drive>"
  NAV_LIBNAVIGATOR="$<TARGET_FILE:navigator_shared>"
  NAV_PYTHON_DIR="${PROJECT_SOURCE_DIR}/python")

target_compile_definitions(test_cli PRIVATE
  NAV_PYTHON_ENV="${nav_python_env}"
  NAV_LIBNAVIGATOR="$<TARGET_FILE:navigator_shared>"
  NAV_PYTHON_DIR="${PROJECT_SOURCE_DIR}/python")

# The install: a consumer project against a moved prefix (tests/install/install_test.sh).
nav_add_test(test_install SOURCES install/install_test.cpp)
add_dependencies(test_install navigator navigator_shared)
target_compile_definitions(test_install PRIVATE NAV_BUILD_DIR="${PROJECT_BINARY_DIR}")

# Benchmarks: build with the release preset and run the programs directly, e.g.
#   build/release/bench/bench_heading_filter
add_executable(bench_heading_filter heading_filter_bench.cpp)
target_link_libraries(bench_heading_filter PRIVATE nav::fusion nav::sim benchmark::benchmark_main)
nav_set_warnings(bench_heading_filter)

add_executable(bench_run run_bench.cpp)
target_link_libraries(bench_run PRIVATE nav::sim benchmark::benchmark_main)
target_compile_definitions(bench_run PRIVATE NAV_NAVIGATOR_EXE="$<TARGET_FILE:navigator>")
add_dependencies(bench_run navigator)
nav_set_warnings(bench_run)

add_executable(bench_maps maps_bench.cpp)
target_link_libraries(bench_maps PRIVATE nav::maps benchmark::benchmark_main)
target_compile_definitions(bench_maps PRIVATE NAV_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  NAV_NAVIGATOR_EXE="$<TARGET_FILE:navigator>")
add_dependencies(bench_maps navigator)
nav_set_warnings(bench_maps)

add_executable(bench_match match_bench.cpp)
target_link_libraries(bench_match PRIVATE nav::mapmatch nav::gps nav::maps benchmark::benchmark_main)
target_compile_definitions(bench_match PRIVATE NAV_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  NAV_NAVIGATOR_EXE="$<TARGET_FILE:navigator>")
add_dependencies(bench_match navigator)
nav_set_warnings(bench_match)

add_executable(bench_engine engine_bench.cpp)
target_link_libraries(bench_engine PRIVATE nav::fusion nav::sim nav::maps benchmark::benchmark_main)
target_compile_definitions(bench_engine PRIVATE NAV_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  NAV_NAVIGATOR_EXE="$<TARGET_FILE:navigator>")
add_dependencies(bench_engine navigator)
nav_set_warnings(bench_engine)

# Benchmarks: build with the release preset and run the programs directly, e.g.
#   build/release/bench/bench_heading_filter
# nav_add_bench(NAME SOURCE LIBS...): one Google Benchmark program that knows the test data and
# the navigator program (for whole-process figures).
function(nav_add_bench name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE NAV_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    NAV_NAVIGATOR_EXE="$<TARGET_FILE:navigator>")
  add_dependencies(${name} navigator)
  nav_set_warnings(${name})
endfunction()

nav_add_bench(bench_nav_filter nav_filter_bench.cpp nav::fusion nav::sim)
nav_add_bench(bench_run run_bench.cpp nav::sim)
nav_add_bench(bench_maps maps_bench.cpp nav::maps)
nav_add_bench(bench_match match_bench.cpp nav::mapmatch nav::gps nav::maps)
nav_add_bench(bench_engine engine_bench.cpp nav::fusion nav::sim nav::maps)
nav_add_bench(bench_soak soak_bench.cpp nav::fusion nav::sim nav::maps)

# Copies of a small OSM extract as one large one, fresh ids each (bench/large_map.sh).
find_package(Osmium REQUIRED)
add_executable(tile_osm tile_osm.cpp)
target_link_libraries(tile_osm PRIVATE Osmium::Osmium)
nav_set_warnings(tile_osm)

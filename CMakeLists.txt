cmake_minimum_required(VERSION 3.25)
project(navigator VERSION 0.1.0 DESCRIPTION "Car positioning engine: heading EKF, dead reckoning, map matching" LANGUAGES CXX)

option(NAV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(NAV_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(NAV_BUILD_FUZZERS "Build the libFuzzer harnesses fuzz_<reader> (clang; the libraries only)" OFF)
option(NAV_FUZZ_TESTS "Register ctest runs of the fuzzers built in build/fuzz (scripts/fuzz.sh)" OFF)

if(NAV_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "NAV_BUILD_FUZZERS needs clang (CXX=clang++): libFuzzer is clang's")
  endif()
  # Coverage for the fuzzer and both sanitizers in every object; the harnesses add the
  # fuzzer's main when they link.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
  set(NAV_BUILD_TESTS OFF)
  set(NAV_BUILD_BENCH OFF)
endif()

include(GNUInstallDirs)
# Every library is built position-independent: they are linked into libnavigator.so too.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake" "/usr/share/cmake/geographiclib")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GeographicLib REQUIRED MODULE)
find_package(SQLite3 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

if(NOT TARGET GeographicLib::GeographicLib)
  add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES
    IMPORTED_LOCATION "${GeographicLib_LIBRARIES}"
    INTERFACE_INCLUDE_DIRECTORIES "${GeographicLib_INCLUDE_DIRS}")
endif()

include(NavWarnings)

add_subdirectory(core)
add_subdirectory(gps)
add_subdirectory(maps)
add_subdirectory(mapmatch)
add_subdirectory(fusion)
if(NAV_BUILD_FUZZERS)
  add_subdirectory(fuzz)  # the readers only: no simulator, no programs
else()
  add_subdirectory(sim)
  add_subdirectory(jobs)
  add_subdirectory(apps)
  add_subdirectory(capi)
  include(NavInstall)  # install(), the CMake package and navigator.pc
endif()

if(NAV_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(NAV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

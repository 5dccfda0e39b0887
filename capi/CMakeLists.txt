# libnavigator.so: the C ABI (navigator/navigator.h) and the C++ engine, maps and matching in one
# shared library; exported as navigator::navigator (cmake/NavInstall.cmake).
# Every object of the five libraries goes in (so that C++ users get the whole engine); linking
# the static libraries as well brings their usage requirements and system libraries, and pulls
# no member twice (the objects already define every symbol).
add_library(navigator_shared SHARED src/navigator_c.cpp src/navigator_batch_c.cpp
  $<TARGET_OBJECTS:nav_core> $<TARGET_OBJECTS:nav_gps> $<TARGET_OBJECTS:nav_maps>
  $<TARGET_OBJECTS:nav_mapmatch> $<TARGET_OBJECTS:nav_fusion> $<TARGET_OBJECTS:nav_jobs>)
add_library(navigator::navigator ALIAS navigator_shared)
set_target_properties(navigator_shared PROPERTIES
  OUTPUT_NAME navigator
  EXPORT_NAME navigator
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})
target_compile_definitions(navigator_shared PRIVATE NAV_VERSION_TEXT="${PROJECT_VERSION}")
target_include_directories(navigator_shared PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/gps/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/maps/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/mapmatch/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/fusion/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(navigator_shared
  PRIVATE nav_jobs nav_fusion nav_mapmatch nav_maps nav_gps nav_core
  PUBLIC Eigen3::Eigen GeographicLib::GeographicLib)
target_link_options(navigator_shared PRIVATE -Wl,--no-undefined)
nav_set_warnings(navigator_shared)

# install(): the program, libnavigator.so with its headers, the World Magnetic Model, the CMake
# package (find_package(navigator CONFIG), target navigator::navigator), navigator.pc and the
# Python binding. Every installed path is relative to the prefix, so an install can be moved.
include(CMakePackageConfigHelpers)

set(NAV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/navigator)
set(NAV_PYTHON_DIR ${CMAKE_INSTALL_DATADIR}/navigator/python)

install(TARGETS navigator RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS navigator_shared EXPORT navigatorTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(part core gps maps mapmatch fusion)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${part}/include/nav DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/capi/include/navigator DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/magnetic/
  DESTINATION ${CMAKE_INSTALL_DATADIR}/navigator/magnetic
  FILES_MATCHING PATTERN "*.wmm" PATTERN "*.wmm.cof" PATTERN "PROVENANCE.md"
  PATTERN "source" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/navigator DESTINATION ${NAV_PYTHON_DIR}
  PATTERN "__pycache__" EXCLUDE)

install(EXPORT navigatorTargets NAMESPACE navigator:: DESTINATION ${NAV_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/navigatorConfig.cmake.in
  ${PROJECT_BINARY_DIR}/navigatorConfig.cmake INSTALL_DESTINATION ${NAV_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/navigatorConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/navigatorConfig.cmake
              ${PROJECT_BINARY_DIR}/navigatorConfigVersion.cmake DESTINATION ${NAV_CMAKE_DIR})

# pkg-config: the prefix is found from the .pc file's own folder (${pcfiledir}).
file(RELATIVE_PATH NAV_PC_TO_PREFIX "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
string(REGEX REPLACE "/$" "" NAV_PC_TO_PREFIX "${NAV_PC_TO_PREFIX}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/navigator.pc.in ${PROJECT_BINARY_DIR}/navigator.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/navigator.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

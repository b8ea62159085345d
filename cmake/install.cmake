# `cmake --install BUILD [--prefix DIR]`: the tool (bin/isph), the libraries, the
# headers (include/isph) and the CMake package, so that another project's
# find_package(isph) links isph::core, isph::io, ... or isph::isph for all of them.
include(CMakePackageConfigHelpers)
set(ISPH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/isph)

install(TARGETS isph_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS isph_core isph_geometry isph_io isph_render isph_run isph_studies isph
  EXPORT isphTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/isph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT isphTargets NAMESPACE isph:: DESTINATION ${ISPH_CMAKE_DIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/isphConfig.cmake.in
  ${PROJECT_BINARY_DIR}/isphConfig.cmake INSTALL_DESTINATION ${ISPH_CMAKE_DIR})
# Before 1.0 a minor version may change the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/isphConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/isphConfig.cmake
  ${PROJECT_BINARY_DIR}/isphConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/FindHYPRE.cmake
  DESTINATION ${ISPH_CMAKE_DIR})

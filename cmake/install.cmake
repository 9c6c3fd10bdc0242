# SPDX-License-Identifier: GPL-3.0-or-later
# The installed C++ package (issue 14; docs/library.md). `cmake --install <build>
# --prefix <p>` puts:
#   <p>/bin/gyrogauss                          the program (statically linked to the library)
#   <p>/lib/libgyrogauss.so*                   the library (shared; see src/CMakeLists.txt)
#   <p>/include/gyrogauss/<module>/<name>.h    every header of src/ but cli/ and report/
#   <p>/include/gyrogauss/gyrogauss.h          the umbrella header (all of the above)
#   <p>/include/gyrogauss/version.h            GYROGAUSS_VERSION "0.1.0" and its parts
#   <p>/lib/cmake/gyrogauss/                   gyrogauss-config.cmake, -config-version.cmake,
#                                              -targets*.cmake: find_package(gyrogauss CONFIG)
#                                              gives the imported target gyrogauss::gyrogauss
# A consumer writes #include <gyrogauss/gyrogauss.h> (or <gyrogauss/dynamics/walk.h>, ...);
# the target puts both <p>/include and <p>/include/gyrogauss on the include path, the
# second because our headers include each other as "core/vec.h", relative to src/.
# cli/ is the program's, report/ the JSON layer the program and the Python module share
# (it includes nlohmann/json): neither is part of the C++ API.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(GG_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/gyrogauss)
set(GG_PUBLIC_HEADER_EXCLUDE "^(cli|report)/")

file(GLOB_RECURSE GG_PUBLIC_HEADERS CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src/*.h)
list(FILTER GG_PUBLIC_HEADERS EXCLUDE REGEX "${GG_PUBLIC_HEADER_EXCLUDE}")
list(SORT GG_PUBLIC_HEADERS)

# version.h and the umbrella header, generated into the build tree.
set(GG_GENERATED_INCLUDE ${PROJECT_BINARY_DIR}/include/gyrogauss)
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.h.in ${GG_GENERATED_INCLUDE}/version.h @ONLY)
set(GG_UMBRELLA_INCLUDES "")
foreach(h ${GG_PUBLIC_HEADERS})
  string(APPEND GG_UMBRELLA_INCLUDES "#include \"${h}\"\n")
endforeach()
configure_file(${PROJECT_SOURCE_DIR}/cmake/gyrogauss.h.in ${GG_GENERATED_INCLUDE}/gyrogauss.h @ONLY)

foreach(h ${GG_PUBLIC_HEADERS})
  get_filename_component(dir ${h} DIRECTORY)
  install(FILES ${PROJECT_SOURCE_DIR}/src/${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gyrogauss/${dir} COMPONENT devel)
endforeach()
install(FILES ${GG_GENERATED_INCLUDE}/version.h ${GG_GENERATED_INCLUDE}/gyrogauss.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gyrogauss COMPONENT devel)

install(TARGETS gyrogauss RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(TARGETS gyrogauss_shared EXPORT gyrogauss-targets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT devel)
install(EXPORT gyrogauss-targets NAMESPACE gyrogauss:: DESTINATION ${GG_INSTALL_CMAKEDIR} COMPONENT devel)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/gyrogauss-config.cmake.in
  ${PROJECT_BINARY_DIR}/gyrogauss-config.cmake INSTALL_DESTINATION ${GG_INSTALL_CMAKEDIR})
# 0.x: a new minor version may break the API, so only the same major.minor is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gyrogauss-config-version.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gyrogauss-config.cmake ${PROJECT_BINARY_DIR}/gyrogauss-config-version.cmake
        DESTINATION ${GG_INSTALL_CMAKEDIR} COMPONENT devel)

# The test of all this (ctest -R install_package): install into a fresh prefix, check the
# installed headers, build examples/cpp against that prefix alone and run it. Not under
# the sanitizers (the installed library would need the consumer built with them too).
if(GG_BUILD_TESTS AND NOT GG_SANITIZE AND NOT GG_FUZZ)
  add_test(NAME install_package
    COMMAND ${CMAKE_COMMAND}
      -DGG_BUILD_DIR=${PROJECT_BINARY_DIR}
      -DGG_SOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DGG_WORK_DIR=${PROJECT_BINARY_DIR}/install-test
      -DGG_CXX_COMPILER=${CMAKE_CXX_COMPILER}
      -DGG_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
      -DGG_BUILD_TYPE=${CMAKE_BUILD_TYPE}
      -DGG_VERSION=${PROJECT_VERSION}
      -P ${PROJECT_SOURCE_DIR}/cmake/test_install.cmake)
  set_tests_properties(install_package PROPERTIES TIMEOUT 600)
endif()

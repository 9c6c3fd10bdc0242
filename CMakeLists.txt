# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.25)

# Release by default; must be set before find_package(CGAL), which otherwise picks its own.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

project(gyrogauss VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GG_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GG_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(GG_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(GG_FUZZ "Build the libFuzzer targets of tools/fuzz (clang only; implies the sanitizers)" OFF)

if(GG_SANITIZE OR GG_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GG_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation everywhere; the fuzzer's main is linked into the targets only.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Eigen through its own config: CGAL's find-module would otherwise hide Eigen3::Eigen.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL 5.5 REQUIRED)
find_package(assimp 5.2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)
# Many disks at once (dynamics/simulate_many.cpp): Debian's libtbb-dev (oneTBB).
find_package(TBB REQUIRED)

add_subdirectory(src)
# cmake --install: headers, the library, the program and the package config (docs/library.md).
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/install.cmake)

if(GG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# The Python module and its pytest suite (python/, docs/python.md); skipped without pybind11.
add_subdirectory(python)

if(GG_FUZZ)
  add_subdirectory(tools/fuzz)
endif()

# The walk stress tool (tools/stress): built with the tests; run by hand, not by ctest.
if(GG_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/stress/CMakeLists.txt)
  add_subdirectory(tools/stress)
endif()

if(GG_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(tools/bench)
  endif()
endif()

# The 3D view: three.js embedded at build time from tools/view/node_modules (tools/setup.sh
# installs it), and the browser tests of tests/browser (docs/view.md).
include(${CMAKE_CURRENT_SOURCE_DIR}/tools/view/view.cmake)

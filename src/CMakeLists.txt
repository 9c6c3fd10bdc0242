# The library: every .cpp below src/ except the command line. Files are globbed so that
# adding a module is adding a file pair; CONFIGURE_DEPENDS re-globs on build.
file(GLOB_RECURSE GG_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER GG_LIB_SOURCES EXCLUDE REGEX "/cli/")

# The few files that include CGAL are compiled apart: CGAL's target adds -frounding-math,
# which we do not want on the hot paths. Add a file here when it starts including CGAL.
set(GG_CGAL_SOURCES)
foreach(f mesh/repair.cpp mesh/validate.cpp reconstruction/jets.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
    list(APPEND GG_CGAL_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  endif()
endforeach()
list(REMOVE_ITEM GG_LIB_SOURCES ${GG_CGAL_SOURCES})
add_library(gyrogauss_lib STATIC ${GG_LIB_SOURCES})
# Unity batches where a build spends its time parsing the same headers again (CI has two
# cores and two full builds: docs/robustness.md, "Rerunning the checks"); the modules with
# hot loops (dynamics, geometry, mesh, io, reconstruction, smooth) stay one file per object, so
# what the compiler inlines into them does not depend on the batching.
set_target_properties(gyrogauss_lib PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
foreach(f ${GG_LIB_SOURCES})
  if(f MATCHES "/(dynamics|geometry|mesh|io|reconstruction|smooth)/")
    set_source_files_properties(${f} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  endif()
endforeach()
# face_frame has an FMA clone (geometry/face_frames.cpp): no contraction of other
# products there, so that both clones give the same bits.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/geometry/face_frames.cpp PROPERTIES
  COMPILE_OPTIONS -ffp-contract=off)
# The walk's inlining by each function's own size, not the file's: GCC caps how much a
# translation unit may grow by inlining (inline-unit-growth) once it is larger than
# large-unit-insns, so that any change elsewhere in walk.cpp (a function removed, one
# added) redecided what is inlined into the hot loops and moved the cached walk by up to
# 6% either way (docs/performance.md, "Eighth pass"). Raised for this file, the cap does
# not apply; bench_walk_oracle's copy of the file takes the same (tools/bench).
set(GG_WALK_COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:--param=large-unit-insns=200000>)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/dynamics/walk.cpp PROPERTIES
  COMPILE_OPTIONS "${GG_WALK_COMPILE_OPTIONS}")
set(GG_WALK_COMPILE_OPTIONS "${GG_WALK_COMPILE_OPTIONS}" PARENT_SCOPE)
if(GG_CGAL_SOURCES)
  add_library(gyrogauss_cgal OBJECT ${GG_CGAL_SOURCES})
  target_include_directories(gyrogauss_cgal PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(gyrogauss_cgal PRIVATE -Wall -Wextra)
  target_link_libraries(gyrogauss_cgal PRIVATE CGAL::CGAL Eigen3::Eigen)
  # CGAL's Eigen-based solvers (SVD of the jet fitting, the eigen-solver of its PCA); without
  # this CGAL falls back to an iterative eigen-solver at tolerance 1e-5.
  target_compile_definitions(gyrogauss_cgal PRIVATE CGAL_EIGEN3_ENABLED)
  target_sources(gyrogauss_lib PRIVATE $<TARGET_OBJECTS:gyrogauss_cgal>)
endif()
set_target_properties(gyrogauss_lib PROPERTIES OUTPUT_NAME gyrogauss)
# Position-independent: the Python module (python/) links this static library into a shared object.
set_target_properties(gyrogauss_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(TARGET gyrogauss_cgal)
  set_target_properties(gyrogauss_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
target_include_directories(gyrogauss_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(gyrogauss_lib PRIVATE -Wall -Wextra)
# CGAL, assimp and Eigen are private: no public header of ours includes them (CGAL only
# in a few .cpp files; see README "Layout").
target_link_libraries(gyrogauss_lib
  PRIVATE assimp::assimp Eigen3::Eigen $<LINK_ONLY:CGAL::CGAL> TBB::tbb
  PUBLIC nlohmann_json::nlohmann_json)

# The installed library (cmake/install.cmake, docs/library.md): a shared library made of
# the same objects (no second compile; they are position-independent), so that a program
# built against the package needs none of our dependencies' CMake configs or headers:
# assimp, CGAL's gmp/mpfr and TBB stay private, behind libgyrogauss.so. The tests, the
# CLI and the Python module keep linking the static gyrogauss_lib.
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/gyrogauss_shared.cpp
     CONTENT "// libgyrogauss.so: its objects are gyrogauss_lib's (src/CMakeLists.txt).\n")
add_library(gyrogauss_shared SHARED ${CMAKE_CURRENT_BINARY_DIR}/gyrogauss_shared.cpp)
target_link_libraries(gyrogauss_shared PRIVATE $<LINK_LIBRARY:WHOLE_ARCHIVE,gyrogauss_lib>)
set_target_properties(gyrogauss_shared PROPERTIES
  OUTPUT_NAME gyrogauss EXPORT_NAME gyrogauss
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_compile_features(gyrogauss_shared INTERFACE cxx_std_20)
target_include_directories(gyrogauss_shared INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:include> $<INSTALL_INTERFACE:include/gyrogauss>)
add_library(gyrogauss::gyrogauss ALIAS gyrogauss_shared)

file(GLOB GG_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(gyrogauss ${GG_CLI_SOURCES})
# The command files all parse CLI11 and nlohmann/json: in batches of 8 the command line
# compiles in a fifth of the time (two objects instead of 15).
set_target_properties(gyrogauss PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
target_compile_options(gyrogauss PRIVATE -Wall -Wextra)
target_link_libraries(gyrogauss PRIVATE gyrogauss_lib CLI11::CLI11 nlohmann_json::nlohmann_json)

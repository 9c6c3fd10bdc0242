# ctest install_package (registered by cmake/install.cmake): the installed package works
# from a fresh prefix alone. Steps, each fatal on failure:
#   1. cmake --install of the build tree (components runtime and devel) into a new,
#      empty prefix;
#   2. the installed headers: none includes a third-party header (CGAL, assimp, Eigen,
#      Boost, TBB, nlohmann, gmp, mpfr), and every "quoted" include resolves inside the
#      installed include/gyrogauss tree;
#   3. examples/cpp configured with CMAKE_PREFIX_PATH = that prefix only (no package
#      registry, no system gyrogauss), checked to have found the package there, built;
#   4. the example run on a bundled mesh (meshes/torus.obj), and the installed program's
#      `gyrogauss info` on it.
foreach(v GG_BUILD_DIR GG_SOURCE_DIR GG_WORK_DIR GG_VERSION)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "test_install.cmake: -D${v}=... is required")
  endif()
endforeach()

set(prefix ${GG_WORK_DIR}/prefix)
set(example_build ${GG_WORK_DIR}/example-build)
file(REMOVE_RECURSE ${GG_WORK_DIR})
file(MAKE_DIRECTORY ${GG_WORK_DIR})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "FAIL: ${cmd} exited with ${rc}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

# 1. install: the C++ package's two components (runtime: the program and the library;
# devel: headers, namelink, CMake files), so that the test needs only the C++ targets
# built (a plain `cmake --install` also installs the Python module, python/).
foreach(component runtime devel)
  run(${CMAKE_COMMAND} --install ${GG_BUILD_DIR} --prefix ${prefix} --component ${component})
endforeach()
foreach(f bin/gyrogauss include/gyrogauss/gyrogauss.h include/gyrogauss/version.h
          include/gyrogauss/dynamics/simulate_many.h lib/cmake/gyrogauss/gyrogauss-config.cmake
          lib/cmake/gyrogauss/gyrogauss-config-version.cmake)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "FAIL: the install has no ${f}")
  endif()
endforeach()
file(GLOB libs ${prefix}/lib*/libgyrogauss.so*)
if(NOT libs)
  message(FATAL_ERROR "FAIL: the install has no lib/libgyrogauss.so")
endif()
if(EXISTS ${prefix}/include/gyrogauss/cli OR EXISTS ${prefix}/include/gyrogauss/report)
  message(FATAL_ERROR "FAIL: cli/ or report/ headers were installed")
endif()

# 2. the headers
file(GLOB_RECURSE headers RELATIVE ${prefix}/include/gyrogauss ${prefix}/include/gyrogauss/*.h)
list(LENGTH headers n_headers)
set(bad "")
foreach(h ${headers})
  file(STRINGS ${prefix}/include/gyrogauss/${h} lines REGEX "^[ \t]*#[ \t]*include")
  get_filename_component(dir ${h} DIRECTORY)
  foreach(line ${lines})
    if(line MATCHES "<(CGAL|assimp|Eigen|eigen3|boost|tbb|oneapi|nlohmann|gmp|mpfr|gmpxx)[/.>]")
      string(APPEND bad "  ${h}: ${line} (a third-party header)\n")
    elseif(line MATCHES "\"([^\"]+)\"")
      set(inc ${CMAKE_MATCH_1})
      if(NOT EXISTS ${prefix}/include/gyrogauss/${dir}/${inc} AND NOT EXISTS ${prefix}/include/gyrogauss/${inc})
        string(APPEND bad "  ${h}: ${line} (not in the installed headers)\n")
      endif()
    endif()
  endforeach()
endforeach()
if(bad)
  message(FATAL_ERROR "FAIL: installed headers that a consumer cannot use as they are:\n${bad}")
endif()
message(STATUS "${n_headers} installed headers, none includes a third-party or missing header")

# 3. the example against the prefix alone
set(args -S ${GG_SOURCE_DIR}/examples/cpp -B ${example_build}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
    -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
if(GG_BUILD_TYPE)
  list(APPEND args -DCMAKE_BUILD_TYPE=${GG_BUILD_TYPE})
endif()
if(GG_CXX_COMPILER)
  list(APPEND args -DCMAKE_CXX_COMPILER=${GG_CXX_COMPILER})
endif()
if(GG_CXX_COMPILER_LAUNCHER)
  list(APPEND args -DCMAKE_CXX_COMPILER_LAUNCHER=${GG_CXX_COMPILER_LAUNCHER})
endif()
run(${CMAKE_COMMAND} ${args})
file(STRINGS ${example_build}/CMakeCache.txt found REGEX "^gyrogauss_DIR:")
string(REGEX REPLACE "^[^=]*=" "" found "${found}")
file(REAL_PATH "${found}" found_real)
file(REAL_PATH "${prefix}" prefix_real)
string(FIND "${found_real}" "${prefix_real}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "FAIL: the example found gyrogauss in '${found}', not in the fresh prefix ${prefix}")
endif()
run(${CMAKE_COMMAND} --build ${example_build})

# 4. run them
set(mesh ${GG_SOURCE_DIR}/meshes/torus.obj)
run(${example_build}/walk_a_disk ${mesh})
message(STATUS "walk_a_disk:\n${run_output}")
if(NOT run_output MATCHES "1000 disks: [0-9]+ crossings")
  message(FATAL_ERROR "FAIL: walk_a_disk printed no result for the 1000 disks")
endif()
run(${prefix}/bin/gyrogauss info ${mesh})
message(STATUS "installed gyrogauss info: ok")
message(STATUS "PASS: gyrogauss ${GG_VERSION} installed into ${prefix}, examples/cpp built against it and run")

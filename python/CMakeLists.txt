# The Python module `gyrogauss` (docs/python.md): pybind11 from Debian (pybind11-dev,
# python3-pybind11), numpy arrays in and out. Built into <build>/python/ so that
# `PYTHONPATH=<build>/python python3 -c "import gyrogauss"` works from the build tree.
# Without pybind11 (or Python's headers) the rest of the build goes on and says so.
# Not in a sanitizer or fuzzing build: an ASan-instrumented module cannot be imported by an
# uninstrumented python3 (the sanitizer runtime must be loaded first).
if(GG_SANITIZE OR GG_FUZZ)
  message(STATUS "gyrogauss Python module: skipped in a sanitizer build (GG_SANITIZE / GG_FUZZ)")
  set(GG_PYTHON_MODULE OFF PARENT_SCOPE)
  return()
endif()

# Debian's interpreter (the one with numpy, pytest, Dask) unless one is named with
# -DPython3_EXECUTABLE: a python3 earlier on PATH (pyenv, conda) usually lacks them.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  # pybind11's config looks for Python itself; point it at the interpreter found above
  # (Debian's /usr/bin/python3, which has numpy) so both agree.
  set(PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE FILEPATH "Python for pybind11")
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "gyrogauss Python module: skipped (pybind11-dev / python3-dev not found; "
                 "apt-get install pybind11-dev python3-pybind11 python3-dev)")
  set(GG_PYTHON_MODULE OFF PARENT_SCOPE)
  return()
endif()
message(STATUS "gyrogauss Python module: pybind11 ${pybind11_VERSION}, ${Python3_EXECUTABLE} (${Python3_VERSION})")
set(GG_PYTHON_MODULE ON PARENT_SCOPE)
set(GG_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)

# NO_EXTRAS: no LTO (GCC 12 prints spurious -Wstringop-overflow at LTO link) and no strip.
pybind11_add_module(gyrogauss_python MODULE NO_EXTRAS gyrogauss_module.cpp)
set_target_properties(gyrogauss_python PROPERTIES
  OUTPUT_NAME gyrogauss
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_compile_options(gyrogauss_python PRIVATE -Wall -Wextra)
target_link_libraries(gyrogauss_python PRIVATE gyrogauss_lib)
# simulate_many (src/dynamics/simulate_many.{h,cpp}, many disks on TBB): bound when the
# library has it (both files: a header alone would leave the module with an undefined symbol).
if(EXISTS ${PROJECT_SOURCE_DIR}/src/dynamics/simulate_many.h AND EXISTS ${PROJECT_SOURCE_DIR}/src/dynamics/simulate_many.cpp)
  target_compile_definitions(gyrogauss_python PRIVATE GG_HAVE_SIMULATE_MANY=1)
endif()

# Installed as a top-level extension module into <prefix>/lib/python3.X/site-packages (the
# posix_prefix scheme: the site directory of a venv made at <prefix>, and what PYTHONPATH
# names for any other prefix; GG_PYTHON_INSTALL_DIR overrides it; docs/python.md).
if(NOT GG_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
      "import sysconfig; print(sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '', 'base': ''}).lstrip('/'))"
    OUTPUT_VARIABLE _gg_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT _gg_platlib)
    set(_gg_platlib lib/python3/site-packages)
  endif()
  set(GG_PYTHON_INSTALL_DIR ${_gg_platlib} CACHE STRING "Install directory of the Python module, relative to the prefix")
endif()
install(TARGETS gyrogauss_python LIBRARY DESTINATION ${GG_PYTHON_INSTALL_DIR} COMPONENT python)

# The pytest suite (tests/python), run by ctest against this build's module and program.
if(GG_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy"
                  RESULT_VARIABLE _gg_no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(_gg_no_pytest)
    message(STATUS "gyrogauss Python tests: skipped (${Python3_EXECUTABLE} has no pytest or numpy; "
                   "apt-get install python3-pytest python3-numpy)")
  else()
    add_test(NAME python_pytest
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider tests/python
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python_pytest PROPERTIES
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GG_CLI=$<TARGET_FILE:gyrogauss>;PYTHONDONTWRITEBYTECODE=1"
      TIMEOUT 300)
  endif()
endif()

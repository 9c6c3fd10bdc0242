# One GoogleTest executable per tests/test_*.cpp, each test registered with ctest.
include(GoogleTest)

get_filename_component(GG_SHARED_DIR ${CMAKE_SOURCE_DIR}/../shared ABSOLUTE)

# The tests' own code at -O1 (after the build type's -O3, so it wins): it is the library
# (src/, at -O3) that they time nothing of and exercise; their bodies compile 30% faster,
# about a minute of the CI's build on two cores (docs/robustness.md, "Rerunning the checks").
add_compile_options(-O1)

add_library(gg_test_support STATIC support/test_support.cpp)
target_include_directories(gg_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gg_test_support PUBLIC gyrogauss_lib GTest::gtest)
target_compile_definitions(gg_test_support PUBLIC
  GG_SHARED_MESHES_DIR="${GG_SHARED_DIR}/meshes"
  GG_BUNDLED_MESHES_DIR="${CMAKE_SOURCE_DIR}/meshes"
  GG_CLI_PATH="$<TARGET_FILE:gyrogauss>")

file(GLOB GG_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${GG_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE gg_test_support gyrogauss_lib GTest::gtest_main)
  # Tests that run the program need it built first (by convention their files mention
  # "cli" in the name); the others need only the library.
  if(name MATCHES "cli")
    add_dependencies(${name} gyrogauss)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
# The jet fitter's test compares with CGAL's Monge_via_jet_fitting, built as jets.cpp is.
if(TARGET test_jet_fit)
  target_link_libraries(test_jet_fit PRIVATE CGAL::CGAL Eigen3::Eigen)
  target_compile_definitions(test_jet_fit PRIVATE CGAL_EIGEN3_ENABLED)
endif()
# Runs the program too (a crashing importer through `gyrogauss info`), without "cli" in its name.
if(TARGET test_import_contained)
  add_dependencies(test_import_contained gyrogauss)
endif()

# The command-line contract of ../shared/CLI.md, checked by the shared script (shapes:
# names, exit codes, JSON fields). Skipped, saying so, where the clone has no ../shared.
if(EXISTS ${GG_SHARED_DIR}/tools/check-cli AND EXISTS /usr/bin/python3)
  add_test(NAME check_cli COMMAND /usr/bin/python3 ${GG_SHARED_DIR}/tools/check-cli $<TARGET_FILE:gyrogauss>)
  set_tests_properties(check_cli PROPERTIES TIMEOUT 600 FAIL_REGULAR_EXPRESSION "^FAIL|\nFAIL")
else()
  message(STATUS "no ../shared/tools/check-cli (or /usr/bin/python3): the CLI contract test is skipped")
endif()

# The bad-input corpus (tests/corpus): inputs generated into the build directory, each run
# through the program; fails on a signal, a hang, a wrong exit code, a message that does
# not name the problem, or a sanitizer report.
if(EXISTS /usr/bin/python3)
  add_test(NAME bad_input_corpus
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/run_corpus.py
                   --binary $<TARGET_FILE:gyrogauss> --out ${CMAKE_CURRENT_BINARY_DIR}/bad_input_corpus)
  set_tests_properties(bad_input_corpus PROPERTIES TIMEOUT 1800 FAIL_REGULAR_EXPRESSION "^FAIL|\nFAIL")
else()
  message(STATUS "no /usr/bin/python3: the bad-input corpus test is skipped")
endif()

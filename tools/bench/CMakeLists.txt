# One Google Benchmark executable per tools/bench/bench_*.cpp (globbed: adding a
# benchmark is adding a file). Each file provides its own main (BENCHMARK_MAIN() or a
# custom one). Benchmarks measure speed; they are not tests and are not run by ctest
# (only the scripts' handling of their arguments is: bench_scripts, below).
# assimp is linked too: bench_load compares our loader with assimp's plain read.
file(GLOB GG_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${GG_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_link_libraries(${name} PRIVATE gyrogauss_lib benchmark::benchmark assimp::assimp)
endforeach()
# bench_jet_fit times CGAL's Monge_via_jet_fitting beside ours, built as jets.cpp is.
if(TARGET bench_jet_fit)
  target_link_libraries(bench_jet_fit PRIVATE CGAL::CGAL Eigen3::Eigen)
  target_compile_definitions(bench_jet_fit PRIVATE CGAL_EIGEN3_ENABLED)
endif()
# assimp_read: the plain assimp read (Triangulate | ValidateDataStructure) that
# tools/bench/import_vs_assimp.sh times beside `gyrogauss info`, as a whole process.
add_executable(assimp_read ${CMAKE_CURRENT_SOURCE_DIR}/assimp_read.cpp)
target_link_libraries(assimp_read PRIVATE assimp::assimp)
# bench_walk_oracle times the walk with its oracle hook (GG_WALK_ORACLE in
# dynamics/walk.cpp): that file is compiled a second time, into this executable only, so
# the library's walk has no hook; its definitions take the place of the archive's.
if(TARGET bench_walk_oracle)
  target_sources(bench_walk_oracle PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../src/dynamics/walk.cpp)
  target_compile_definitions(bench_walk_oracle PRIVATE GG_WALK_ORACLE)
  # The library's options for that file (src/CMakeLists.txt: GG_WALK_COMPILE_OPTIONS).
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/../../src/dynamics/walk.cpp PROPERTIES
    COMPILE_OPTIONS "${GG_WALK_COMPILE_OPTIONS}")
endif()

# bench_pairs.sh and walk_ratios.sh (the paired comparisons docs/performance.md quotes):
# their exit codes and messages on bad arguments, and one real comparison's output line.
add_test(NAME bench_scripts COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_scripts.sh $<TARGET_FILE:bench_walk>)
set_tests_properties(bench_scripts PROPERTIES TIMEOUT 300)

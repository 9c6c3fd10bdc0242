# The walk stress tool: run by hand (see walk_stress.cpp), not by ctest; the CI version
# is tests/test_walk_stress.cpp.
add_executable(walk_stress walk_stress.cpp)
target_compile_options(walk_stress PRIVATE -Wall -Wextra)
target_link_libraries(walk_stress PRIVATE gyrogauss_lib)

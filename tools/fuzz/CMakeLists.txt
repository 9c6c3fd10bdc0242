# libFuzzer targets, one per tools/fuzz/fuzz_*.cpp (globbed: adding a target is adding a
# file). Built only with -DGG_FUZZ=ON and clang; tools/fuzz/run.sh runs them for a time.
file(GLOB GG_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${GG_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE gyrogauss_lib)
endforeach()

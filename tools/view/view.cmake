# The 3D view's build steps (docs/view.md), included from the top-level CMakeLists.txt:
# 1. three.js embedded into the program: at every build, embed_three.cmake reads
#    tools/view/node_modules/three (installed by tools/setup.sh: npm ci from the committed
#    package-lock.json) into ${CMAKE_BINARY_DIR}/generated/three_embed.cpp, rewritten only
#    when its content changes. Without node_modules the sources are empty strings: the
#    build succeeds and `gyrogauss view` / `--html` say to run tools/setup.sh and rebuild.
#    Nothing is downloaded at build time.
# 2. The browser and VTK tests of tests/browser, registered with ctest.
set(GG_THREE_DIR ${CMAKE_CURRENT_LIST_DIR}/node_modules/three)
set(GG_THREE_EMBED_CPP ${CMAKE_BINARY_DIR}/generated/three_embed.cpp)
if(NOT EXISTS ${GG_THREE_EMBED_CPP})
  # A first version at configure time, so the file exists before the first build.
  execute_process(COMMAND ${CMAKE_COMMAND} -DTHREE_DIR=${GG_THREE_DIR} -DOUT=${GG_THREE_EMBED_CPP}
                          -P ${CMAKE_CURRENT_LIST_DIR}/embed_three.cmake)
endif()
add_custom_target(gg_three_embed
  COMMAND ${CMAKE_COMMAND} -DTHREE_DIR=${GG_THREE_DIR} -DOUT=${GG_THREE_EMBED_CPP}
          -P ${CMAKE_CURRENT_LIST_DIR}/embed_three.cmake
  BYPRODUCTS ${GG_THREE_EMBED_CPP}
  COMMENT "three.js for gyrogauss view (tools/view/node_modules/three)"
  VERBATIM)
target_sources(gyrogauss_lib PRIVATE ${GG_THREE_EMBED_CPP})
add_dependencies(gyrogauss_lib gg_three_embed)
if(EXISTS ${GG_THREE_DIR}/build/three.module.min.js)
  message(STATUS "three.js found in ${GG_THREE_DIR}: gyrogauss view embeds it")
else()
  message(STATUS "no ${GG_THREE_DIR}: gyrogauss view is built without three.js (run tools/setup.sh, then rebuild)")
endif()

if(GG_BUILD_TESTS AND EXISTS ${CMAKE_SOURCE_DIR}/tests/browser/CMakeLists.txt)
  add_subdirectory(${CMAKE_SOURCE_DIR}/tests/browser ${CMAKE_BINARY_DIR}/tests/browser)
endif()

# A program built against the installed gyrogauss package (docs/library.md):
#   cmake --install build --prefix $HOME/.local
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=$HOME/.local
#   cmake --build build-example && build-example/walk_a_disk meshes/torus.obj
cmake_minimum_required(VERSION 3.25)
project(gyrogauss_example LANGUAGES CXX)

find_package(gyrogauss 0.1 CONFIG REQUIRED)

add_executable(walk_a_disk main.cpp)
target_link_libraries(walk_a_disk PRIVATE gyrogauss::gyrogauss)

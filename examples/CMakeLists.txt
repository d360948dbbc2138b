# A program that uses only the installed primshade package:
#   cmake -S examples -B build/examples -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
project(primshade_example LANGUAGES CXX)
find_package(primshade 0.1 REQUIRED)
add_executable(shade_example shade_example.cpp)
target_compile_features(shade_example PRIVATE cxx_std_20)
target_link_libraries(shade_example PRIVATE primshade::core primshade::image primshade::cpu)

cmake_minimum_required(VERSION 3.25)
project(primshade VERSION 0.1.0 DESCRIPTION "Dynamic stylized shading primitives" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build shared libraries" ON)
option(PRIMSHADE_BUILD_TESTS "Build the test suite" ON)
option(PRIMSHADE_BUILD_BENCH "Build the benchmarks" ON)
option(PRIMSHADE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH OFF)
include(cmake/PrimshadeWarnings.cmake)

if(PRIMSHADE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(hwy REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(assimp REQUIRED)

add_subdirectory(src/core)
add_subdirectory(src/image)
add_subdirectory(src/geometry)
add_subdirectory(src/cpu)
add_subdirectory(apps/cli)

if(PRIMSHADE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PRIMSHADE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# Installation: bin/primshade, the libraries, public headers and a CMake package.
include(CMakePackageConfigHelpers)
install(DIRECTORY include/primshade DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT primshadeTargets NAMESPACE primshade:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/primshade)
configure_package_config_file(cmake/primshadeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/primshadeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/primshade)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/primshadeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/primshadeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/primshadeConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/primshade)

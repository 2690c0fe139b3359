cmake_minimum_required(VERSION 3.22)
project(stylewalk VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra)

option(STYLEWALK_BUILD_TESTS "Build the tests" ON)
option(STYLEWALK_BUILD_BENCH "Build the benchmarks" ON)

# Every dependency is a Debian bookworm package listed in deps/debian-packages.txt.
find_package(mujoco REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Torch REQUIRED)  # libtorch: learn/ only
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(glfw3 REQUIRED)

add_subdirectory(src/stylewalk)
add_subdirectory(apps)

if(STYLEWALK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STYLEWALK_BUILD_BENCH)
  add_subdirectory(bench)
endif()

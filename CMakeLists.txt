cmake_minimum_required(VERSION 3.20)
project(isph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ISPH_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(ISPH_BUILD_BENCH "Build the micro-benchmarks" ${PROJECT_IS_TOP_LEVEL})

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(CLI11 CONFIG REQUIRED)
# giflib (Debian libgif-dev) for the animations of `isph reproduce`.
find_package(GIF 5 REQUIRED)
# hypre's BoomerAMG (Debian libhypre-dev, which brings Open MPI) for the multigrid
# preconditioner of the pressure solve (src/linalg/amg.cpp); cmake/FindHYPRE.cmake
# finds it, since Debian ships no CMake or pkg-config file for hypre. Only MPI's C
# interface is used (through hypre), from C++: the CXX component with the deprecated
# C++ bindings skipped.
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(HYPRE REQUIRED)
# zlib (Debian zlib1g-dev) for the CRC-32 of every checkpoint section (src/io/checkpoint.cpp).
find_package(ZLIB REQUIRED)

# Warnings on for everything we compile; third-party headers come in as SYSTEM.
add_library(isph_warnings INTERFACE)
target_compile_options(isph_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion)

# The libraries, one per concern (src/CMakeLists.txt), and the umbrella isph::isph.
include(GNUInstallDirs)
add_subdirectory(src)

# The command-line tool, build/isph (apps/isph/CMakeLists.txt).
add_subdirectory(apps/isph)

# cmake --install: the tool, the libraries, the headers and the CMake package isph.
include(cmake/install.cmake)

# Every test (tests/, bench/) runs with OpenMP's passive wait: `ctest -j2` runs two tests of
# two threads each on the two cores, and threads that spin at a barrier take the core the
# other test's threads need (small cases then ran many times slower than alone).
set(ISPH_TEST_ENVIRONMENT "OMP_WAIT_POLICY=passive")
if(ISPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ISPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()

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
# preconditioner of the pressure solve (src/linalg/amg.cpp). Debian ships no CMake or
# pkg-config file for hypre. Only MPI's C interface is used (through hypre), from C++:
# the CXX component with the deprecated C++ bindings skipped.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI REQUIRED COMPONENTS CXX)
find_path(HYPRE_INCLUDE_DIR HYPRE_parcsr_ls.h PATH_SUFFIXES hypre REQUIRED)
find_library(HYPRE_LIBRARY HYPRE REQUIRED)
# zlib (Debian zlib1g-dev) for the CRC-32 of every checkpoint section (src/io/checkpoint.cpp).
find_package(ZLIB REQUIRED)

# Warnings on for everything we compile; third-party headers come in as SYSTEM.
add_library(isph_warnings INTERFACE)
target_compile_options(isph_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion)

# Built-in cases: each cases/NAME/case.toml is compiled into the library so that
# `isph show NAME` prints exactly the file that ships in the repository.
file(GLOB ISPH_CASE_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases/*/case.toml)
set(ISPH_BUILTIN_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/builtin_cases.cpp)
add_custom_command(
  OUTPUT ${ISPH_BUILTIN_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${ISPH_BUILTIN_CPP} -DCASES_DIR=${CMAKE_CURRENT_SOURCE_DIR}/cases
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_cases.cmake
  DEPENDS ${ISPH_CASE_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_cases.cmake
  COMMENT "Embedding built-in case files")

file(GLOB_RECURSE ISPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(isph ${ISPH_SOURCES} ${ISPH_BUILTIN_CPP})
add_library(isph::isph ALIAS isph)
target_include_directories(isph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(isph PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PkgConfig::TOMLPP
  PRIVATE PkgConfig::CAIRO GIF::GIF ${HYPRE_LIBRARY} MPI::MPI_CXX ZLIB::ZLIB isph_warnings)
target_include_directories(isph SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR})
# Eigen's own OpenMP in the sparse solve costs more than it gains at the sizes of the
# paper's case (measured: 3.4 s against 2.6 s for the same 1830 solves); the SPH stages
# are parallel themselves.
target_compile_definitions(isph PUBLIC EIGEN_DONT_PARALLELIZE)
# The library never reads errno: without -fno-math-errno every std::sqrt of the pair loops
# carries a test and a branch to the libm call that would set it for a negative argument.
# Nor does it trap on floating-point exceptions: with -fno-trapping-math the compiler may
# evaluate both sides of a select (1 / (r (r^2 + eta^2)) where r = 0, thrown away) and so
# vectorise the pair-cache loop (include/isph/operators/pairs.hpp).
target_compile_options(isph PRIVATE -fno-math-errno -fno-trapping-math)
# Code for the instruction set of the machine that builds it, as HPC codes do by default
# (measured on the CI machine, AMD EPYC Zen 4: the paper's case 9 % faster than the
# generic x86-64 build, docs/performance.md). OFF gives a binary that runs on any x86-64.
# PUBLIC: Eigen's alignment of fixed-size types follows the vector width, so the tests
# and tools that link the library must be compiled for the same one. FMA contraction
# stays off, so that our expressions round as in the generic build (only Eigen's own
# SIMD sums differ with the vector width): the hydrostatic case at rest then ends its
# second with the generic build's fastest particle, 4.0 mm/s, where contraction gives
# 11.4 mm/s. Both lie within the 2 to 11 mm/s that the particle reaches during the run;
# contraction buys no speed here (measured the same within 1 %).
option(ISPH_NATIVE "Compile for the building machine's instruction set (-march=native)" ON)
if(ISPH_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native ISPH_HAVE_MARCH_NATIVE)
  if(ISPH_HAVE_MARCH_NATIVE)
    target_compile_options(isph PUBLIC -march=native -ffp-contract=off)
  else()
    message(STATUS "isph: the compiler does not take -march=native; building for the generic target")
  endif()
endif()
# isph validate reads its published reference tables from data/reference and draws its
# plots with tools/plot_validation.py (both overridable at run time, see validate.hpp).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/validate/validate.cpp PROPERTIES COMPILE_DEFINITIONS
  "ISPH_REFDATA_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/data/reference\";ISPH_PLOT_SCRIPT=\"${CMAKE_CURRENT_SOURCE_DIR}/tools/plot_validation.py\"")


add_executable(isph_cli apps/isph/main.cpp)
set_target_properties(isph_cli PROPERTIES OUTPUT_NAME isph)
target_link_libraries(isph_cli PRIVATE isph::isph CLI11::CLI11 isph_warnings)

if(ISPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ISPH_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

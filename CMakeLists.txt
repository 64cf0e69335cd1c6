cmake_minimum_required(VERSION 3.25)
project(hydroarc VERSION 0.1.0 LANGUAGES CXX)

# hydroarc: an emulated hydraulic swing joint, the controllers of Xia et al. (2022),
# and the comparative study. One library per folder; dependencies run one way:
#   plant, trajectories  <-  controllers, identification  <-  bench (runner, CLI)
#   reports (markdown + figures from CSV) knows nothing of how a run was simulated.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(HYDROARC_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(HYDROARC_BENCHMARKS "Build the Google Benchmark programs" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
# Portable by default. -DHYDROARC_ARCH=x86-64-v3 (or native) lets the compiler use AVX2: a sweep
# ran 24% faster here, but the results then differ in the last bits from a portable build's
# (Eigen's vectorised sums), so numbers depend on how the program was built (bench/README.md).
set(HYDROARC_ARCH "" CACHE STRING "target instruction set for -march (empty: the compiler's portable default)")
if(HYDROARC_ARCH)
  add_compile_options(-march=${HYDROARC_ARCH} -ffp-contract=off)
endif()
# The plant's right-hand side and its RK4 loop live in different files; link-time
# optimisation lets the compiler inline one into the other (measured: bench/README.md).
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT HYDROARC_SANITIZE)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT ipo_ok OUTPUT ipo_msg)
  if(ipo_ok)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
  endif()
endif()
if(HYDROARC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(fmt REQUIRED)
find_package(GTest REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(plant)
add_subdirectory(trajectories)
add_subdirectory(controllers)
add_subdirectory(identification)
add_subdirectory(reports)
add_subdirectory(bench)

enable_testing()
add_subdirectory(tests)

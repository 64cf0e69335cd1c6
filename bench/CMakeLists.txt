# bench: what runs the study, in three layers, each a library that knows only those below it
# (tests/check_layering.cmake checks the includes):
#   core/        one plant: configuration I/O, the closed loop, metrics, limit cycles, the
#                identification as the study uses it, outputs, plug-ins, the one-plant tuning
#   population/  many plants: the ranges file, the sweep (shards, merge, replay), the
#                population tuning (pagmo2, NLopt)
#   reproduce/   the study end to end: identification, studies, held-out sweep, report
# and src/programs/ (the CLI, hydroarc_mpi, the benchmarks) and python/ on top of them all.
add_library(hydroarc_bench
  src/core/files.cpp
  src/core/identify.cpp
  src/core/metrics.cpp
  src/core/oscillation.cpp
  src/core/outputs.cpp
  src/core/plugins.cpp
  src/core/runner.cpp
  src/core/study_config.cpp
  src/core/tuning.cpp)
target_include_directories(hydroarc_bench PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(hydroarc_bench PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)  # the shipped configs
hydroarc_library(hydroarc_bench bench)
target_link_libraries(hydroarc_bench PRIVATE hydroarc_reports)
target_link_libraries(hydroarc_bench PUBLIC hydroarc_identification hydroarc_controllers hydroarc_plant hydroarc_trajectories
  tomlplusplus::tomlplusplus fmt::fmt Threads::Threads ${CMAKE_DL_LIBS})

add_library(hydroarc_population src/population/population_tuning.cpp src/population/race.cpp src/population/sweep.cpp
  src/population/sweep_ranges.cpp)
hydroarc_library(hydroarc_population population)
target_link_libraries(hydroarc_population PUBLIC hydroarc_bench PRIVATE hydroarc_reports Pagmo::pagmo NLopt::nlopt)

add_library(hydroarc_reproduce src/reproduce/reproduce.cpp)
hydroarc_library(hydroarc_reproduce reproduce)
target_link_libraries(hydroarc_reproduce PUBLIC hydroarc_population PRIVATE hydroarc_reports)

# The configs the report runs ship as TOML files; the program embeds them so it runs from
# anywhere. configure_file rewrites the header only when a config changed (no relink else).
set(embedded "#pragma once\n// Generated from bench/configs/*.toml by CMake.\n")
foreach(name paper_gains ideal_profile ideal_first_study sweep_ranges population_tuned population_tuned_no_inverse one_plant)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/configs/${name}.toml text)
  string(APPEND embedded "inline constexpr const char* k_${name}_toml = R\"toml(${text})toml\";\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS configs/${name}.toml)
endforeach()
# The tuning's spread (make tune-spread), which the report's ranking reads; none until measured.
set(spread "")
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/configs/tuning_spread.csv)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/configs/tuning_spread.csv spread)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS configs/tuning_spread.csv)
endif()
string(APPEND embedded "inline constexpr const char* k_tuning_spread_csv = R\"csv(${spread})csv\";\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/configs_toml.hpp.in "${embedded}")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/generated/configs_toml.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/configs_toml.hpp COPYONLY)

# The commit the report names; configure runs on every `make build`, so it stays current.
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} describe --always --dirty --abbrev=12
  OUTPUT_VARIABLE HYDROARC_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT HYDROARC_COMMIT)
  set(HYDROARC_COMMIT "unknown")
endif()
set_source_files_properties(src/reproduce/reproduce.cpp PROPERTIES COMPILE_DEFINITIONS HYDROARC_COMMIT="${HYDROARC_COMMIT}")
set_source_files_properties(src/population/sweep.cpp PROPERTIES COMPILE_DEFINITIONS
  HYDROARC_BUILD="${HYDROARC_COMMIT}$<$<BOOL:${HYDROARC_ARCH}>: -march=${HYDROARC_ARCH}>")
# The command line: one file per subcommand (src/programs/cli/), private to the program.
set(cli src/programs/cli)
add_executable(hydroarc ${cli}/main.cpp ${cli}/common.cpp ${cli}/config_command.cpp ${cli}/simulate_command.cpp
  ${cli}/run_command.cpp ${cli}/sweep_command.cpp ${cli}/study_command.cpp ${cli}/identify_command.cpp
  ${cli}/tune_command.cpp ${cli}/reproduce_command.cpp)
target_include_directories(hydroarc PRIVATE src/programs)
target_link_libraries(hydroarc PRIVATE hydroarc_reproduce hydroarc_population CLI11::CLI11)

# The sweep over the ranks of an MPI job, where OpenMPI (or another MPI) is installed.
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  add_executable(hydroarc_mpi src/programs/mpi/main.cpp src/programs/mpi/sweep_over_ranks.cpp
    src/programs/mpi/tune_over_ranks.cpp)
  target_include_directories(hydroarc_mpi PRIVATE src/programs)
  target_link_libraries(hydroarc_mpi PRIVATE hydroarc_population CLI11::CLI11 MPI::MPI_CXX)
else()
  message(STATUS "MPI not found: hydroarc_mpi is not built (Debian: libopenmpi-dev openmpi-bin)")
endif()

if(HYDROARC_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(hydroarc_benchmarks src/programs/benchmarks.cpp)
  target_link_libraries(hydroarc_benchmarks PRIVATE hydroarc_population benchmark::benchmark)
endif()

# The Python module `hydroarc` (pybind11), for the Python that Debian's python3-numpy and
# python3-pytest install into: /usr/bin/python3 unless -DHYDROARC_PYTHON=... says otherwise.
find_program(HYDROARC_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(HYDROARC_PYTHON NAMES python3)
if(HYDROARC_PYTHON AND NOT HYDROARC_SANITIZE)  # an instrumented module cannot load into python3
  set(Python_EXECUTABLE ${HYDROARC_PYTHON})
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
endif()
if(pybind11_FOUND)
  pybind11_add_module(hydroarc_python python/module.cpp python/common.cpp python/config.cpp python/controller_io.cpp
    python/runs.cpp)
  set_target_properties(hydroarc_python PROPERTIES OUTPUT_NAME hydroarc
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
  target_link_libraries(hydroarc_python PRIVATE hydroarc_population hydroarc_reports)
  target_link_options(hydroarc_python PRIVATE -Wl,--exclude-libs,ALL)  # only PyInit_hydroarc is exported
  set(HYDROARC_PYTHON_MODULE_DIR ${CMAKE_BINARY_DIR}/python PARENT_SCOPE)
else()
  message(STATUS "pybind11 not found: the Python module is not built (Debian: pybind11-dev python3-dev)")
endif()

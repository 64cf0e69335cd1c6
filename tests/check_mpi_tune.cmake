# mpirun -n 2 hydroarc_mpi tune and hydroarc tune (one process) find the same gains: the same
# search log and per-plant costs byte for byte, and the same gains.toml but for its command line.
# Usage: cmake -DMPIEXEC=mpirun -DMPI_PROGRAM=hydroarc_mpi -DCLI=hydroarc -DDIR=scratch -DCONFIG=short.toml -P check_mpi_tune.cmake
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
# Short references: the mechanism, not the numbers.
file(WRITE ${DIR}/short.toml "[identification]\nduration_s = 12\n[trajectories.sine]\nperiods = 1\n")
set(args tune --controller pid --population 5 --seed 5 --budget 14 --config ${DIR}/short.toml --quiet)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
execute_process(COMMAND ${MPIEXEC} -n 2 --oversubscribe ${MPI_PROGRAM} ${args} --out ${DIR}/mpi
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "mpirun -n 2 hydroarc_mpi tune failed (${rc}):\n${out}\n${err}")
endif()
execute_process(COMMAND ${CLI} ${args} --threads 1 --out ${DIR}/one RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hydroarc tune failed (${rc}): ${err}")
endif()
foreach(f search.csv plants.csv)
  file(READ ${DIR}/mpi/${f} a)
  file(READ ${DIR}/one/${f} b)
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "${f} differs between 2 MPI ranks and one process")
  endif()
endforeach()
file(STRINGS ${DIR}/mpi/gains.toml a REGEX "^[^#]|^# [^c]")  # every line but '# command: ...'
file(STRINGS ${DIR}/one/gains.toml b REGEX "^[^#]|^# [^c]")
if(NOT a STREQUAL b)
  message(FATAL_ERROR "gains.toml differs between 2 MPI ranks and one process:\n${a}\n---\n${b}")
endif()
file(REMOVE_RECURSE ${DIR})
message(STATUS "2 MPI ranks and one process tuned the same gains")

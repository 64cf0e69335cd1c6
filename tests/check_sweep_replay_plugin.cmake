# A replay with the plug-in the sweep ran gives its row; with another build of it (here the
# same file with a byte appended: still loadable, other bytes) it is refused with both digests.
# Usage: cmake -DCLI=hydroarc -DPLUGIN=test_plugin_smc.so -DDIR=scratch -P check_sweep_replay_plugin.cmake
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
file(COPY_FILE ${PLUGIN} ${DIR}/libmine.so)
# A short pipeline: one plant, one parameter drawn, the excitation and the sines shortened.
file(WRITE ${DIR}/base.toml "[identification]\nduration_s = 12.0\n[trajectories.sine]\nperiods = 2\n")
file(WRITE ${DIR}/ranges.toml
  "[plant.valve.natural_frequency_Hz]\ndistribution = \"uniform\"\nmin = 60.0\nmax = 100.0\nsource = \"test\"\n")
execute_process(COMMAND ${CLI} sweep --plants 1 --quiet --threads 1 --config ${DIR}/base.toml --ranges ${DIR}/ranges.toml
                --plugin ${DIR}/libmine.so --out ${DIR}/sweep RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the sweep failed (${rc}): ${err}")
endif()
set(replay ${CLI} run --sweep ${DIR}/sweep --plant 0 --set 1 --controller smc --plugin ${DIR}/libmine.so)
execute_process(COMMAND ${replay} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the replay with the sweep's own plug-in failed (${rc}): ${err}")
endif()
file(APPEND ${DIR}/libmine.so "x")
execute_process(COMMAND ${replay} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "the sweep ran plug-in [^ ]*libmine.so with FNV-1a [0-9a-f]+; loaded here: [^ ]*libmine.so with FNV-1a [0-9a-f]+")
  message(FATAL_ERROR "a replay with another build of the plug-in was not refused (${rc}):\n${out}\n${err}")
endif()
file(REMOVE_RECURSE ${DIR})
message(STATUS "the replay ran with the sweep's plug-in and refused another build of it")

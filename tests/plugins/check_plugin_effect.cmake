# A plant effect from a plug-in (tests/plugins/gas_strut.cpp): `hydroarc config` prints its
# table; a config sets it (300 N m/rad about 0.5 rad: 360 N m at Set 1's start, q0 = -0.7 rad,
# which the cylinder holds; 1000 N m/rad trips the run, the actuator at its limit); an
# out-of-range value is refused with the file and the key; a run with the strut on differs
# from the same run with it off; and without --plugin its table is an unknown key.
# Run by CTest: cmake -DCLI=... -DPLUGIN=<gas_strut.so> -DDIR=... -P check_plugin_effect.cmake
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
execute_process(COMMAND ${CLI} config --plugin ${PLUGIN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "\n\\[plant\\.plugin_strut\\]\nenabled = false[^\n]*\nstiffness_Nm_rad = 300\\.0 ")
  message(FATAL_ERROR "hydroarc config --plugin: no [plant.plugin_strut] table (${rc}):\n${err}")
endif()
file(WRITE ${DIR}/on.toml "[plant.plugin_strut]\nenabled = true\nstiffness_Nm_rad = 300\nneutral_angle_rad = 0.5\n")
file(WRITE ${DIR}/off.toml "[plant.plugin_strut]\nenabled = false\n")
file(WRITE ${DIR}/bad.toml "[plant.plugin_strut]\nstiffness_Nm_rad = -1\n")
foreach(case on off)
  execute_process(COMMAND ${CLI} run --set 1 --controller pid --no-identify --plugin ${PLUGIN} --config ${DIR}/${case}.toml
                  RESULT_VARIABLE rc OUTPUT_VARIABLE ${case} ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "hydroarc run with the strut ${case} failed (${rc}):\n${err}")
  endif()
endforeach()
if(on STREQUAL off)
  message(FATAL_ERROR "the strut switched on changed nothing:\n${on}")
endif()
execute_process(COMMAND ${CLI} config --plugin ${PLUGIN} --config ${DIR}/bad.toml RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "bad.toml: key 'plant.plugin_strut.stiffness_Nm_rad': -1 N m/rad is outside")
  message(FATAL_ERROR "an out-of-range strut was not refused with its key (${rc}):\n${err}")
endif()
execute_process(COMMAND ${CLI} config --config ${DIR}/on.toml RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "on.toml: key 'plant.plugin_strut[^']*': unknown key")
  message(FATAL_ERROR "without --plugin the strut's table was not refused (${rc}):\n${err}")
endif()
file(REMOVE_RECURSE ${DIR})
message(STATUS "a plug-in's plant effect is configured, checked and felt")

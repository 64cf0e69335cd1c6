# The example plug-in, as an outside user builds and uses it:
#  1. install this build (cmake --install) into WORK_DIR/install;
#  2. configure examples/sliding_mode as a fresh project against the installed package;
#  3. load it into the installed program: a reproduce whose metrics.csv and REPORT.md show it.
# Run by CTest: cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -P check_plugin_example.cmake
file(REMOVE_RECURSE ${WORK_DIR})
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${cmd}\n${out}\n${err}")
  endif()
endfunction()

set(prefix ${WORK_DIR}/install)
step(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
step(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/sliding_mode -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${prefix})
step(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
set(plugin ${WORK_DIR}/build/libhydroarc_sliding_mode.so)
if(NOT EXISTS ${plugin})
  message(FATAL_ERROR "the example did not build ${plugin}")
endif()

step(${prefix}/bin/hydroarc reproduce --plugin ${plugin} --out ${WORK_DIR}/results --sweep-plants 4 --threads 2)
file(READ ${WORK_DIR}/results/study/metrics.csv metrics)
string(REGEX MATCHALL ",smc,[^\n]*,ok," rows "${metrics}")
list(LENGTH rows n)
if(NOT n EQUAL 4)
  message(FATAL_ERROR "metrics.csv has ${n} rows of smc that ran (ok), not 4:\n${metrics}")
endif()
file(READ ${WORK_DIR}/results/REPORT.md report)
foreach(needle "| SMC |" "SMC (not in the paper)")
  string(FIND "${report}" "${needle}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "REPORT.md does not show the plug-in's controller ('${needle}')")
  endif()
endforeach()
message(STATUS "the example plug-in built against ${prefix} and appears in metrics.csv and REPORT.md")

# Outputs that are not files, and output directories another hydroarc holds: each command is
# refused with the path and the reason, exit 2, before it computes anything (nothing on stdout),
# and the target is left as it was.
# A device node made with mknod under DIR (a FIFO where mknod is not permitted), never /dev.
# Usage: cmake -DCLI=hydroarc -DDIR=scratch -P check_outputs.cmake
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
set(node ${DIR}/null)
execute_process(COMMAND mknod ${node} c 1 3 RESULT_VARIABLE rc ERROR_QUIET)
set(kind "character device")
if(NOT rc EQUAL 0)
  execute_process(COMMAND mkfifo ${node} COMMAND_ERROR_IS_FATAL ANY)
  set(kind "FIFO")
endif()
execute_process(COMMAND stat -c %F ${node} OUTPUT_VARIABLE before OUTPUT_STRIP_TRAILING_WHITESPACE)
file(WRITE ${DIR}/volts.csv "t_s,u_V\n0,0\n0.1,0\n")

# refused(<message regex> <command...>)
function(refused message)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2 OR NOT err MATCHES "hydroarc: error: ${message}" OR NOT out STREQUAL "")
    message(FATAL_ERROR "${ARGN}: expected exit 2, nothing on stdout and '${message}', got ${rc}:\n${out}\n${err}")
  endif()
endfunction()

set(file_msg "${node}: is a ${kind}, not a regular file; an output is written whole beside its target and renamed over it")
refused("${file_msg}" ${CLI} run --set 1 --controller pid --out ${node})
refused("${file_msg}" ${CLI} simulate --input ${DIR}/volts.csv --out ${node})
refused("${file_msg}" ${CLI} identify --record-out ${node})
refused("${file_msg}" ${CLI} identify --out ${node})
set(dir_msg "${node}: is a ${kind}, not a directory")
refused("${dir_msg}" ${CLI} sweep --plants 1 --quiet --out ${node})
refused("${dir_msg}" ${CLI} study --traces none --no-identify --out ${node})
refused("${dir_msg}" ${CLI} reproduce --out ${node})
# A link to the node is the node.
file(CREATE_LINK ${node} ${DIR}/link.csv SYMBOLIC)
refused("${DIR}/link.csv: is a symbolic link to a ${kind}, not a regular file" ${CLI} run --set 1 --controller pid --out ${DIR}/link.csv)
execute_process(COMMAND stat -c %F ${node} OUTPUT_VARIABLE after OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT after STREQUAL before)
  message(FATAL_ERROR "${node} was a ${before}, is now a ${after}")
endif()

# A file under a path that cannot be a directory (a regular file on the way): refused before
# the run, not after it printed its metrics.
file(WRITE ${DIR}/plain "not a directory\n")
set(under_msg "${DIR}/plain/x.csv: cannot create its directory: ${DIR}/plain is a regular file")
refused("${under_msg}" ${CLI} run --set 1 --controller pid --no-identify --out ${DIR}/plain/x.csv)
refused("${DIR}/plain/sub/x.toml: cannot create its directory: ${DIR}/plain is a regular file"
        ${CLI} identify --out ${DIR}/plain/sub/x.toml)
# A path that names a directory is no file to write (it failed only at the rename, after the run).
refused("${DIR}/out/: names a directory, not a file" ${CLI} run --set 1 --controller pid --no-identify --out ${DIR}/out/)
refused("${DIR}/x.csv/\\.: names a directory, not a file" ${CLI} simulate --input ${DIR}/volts.csv --out ${DIR}/x.csv/.)
if(EXISTS ${DIR}/out)
  message(FATAL_ERROR "run --out ${DIR}/out/ was refused, yet made ${DIR}/out")
endif()

# A directory another hydroarc writes: its lock held here (flock(1), as hydroarc's own flock),
# with the holder's pid in the file as hydroarc writes it.
foreach(command "sweep;--plants;1;--quiet" "study;--traces;none;--no-identify")
  file(REMOVE_RECURSE ${DIR}/held)
  file(WRITE ${DIR}/held/.hydroarc.lock "4242\n")
  refused("${DIR}/held is being written by another hydroarc \\(pid 4242\\)"
          flock ${DIR}/held/.hydroarc.lock ${CLI} ${command} --out ${DIR}/held)
  file(GLOB left LIST_DIRECTORIES true RELATIVE ${DIR}/held ${DIR}/held/* ${DIR}/held/.*)
  if(NOT left STREQUAL ".hydroarc.lock")
    message(FATAL_ERROR "hydroarc ${command} refused, yet wrote into ${DIR}/held: ${left}")
  endif()
endforeach()
file(REMOVE_RECURSE ${DIR})
message(STATUS "refused: a ${kind} as a file or a directory, a link to it, a file under a file, two directories held by another hydroarc")

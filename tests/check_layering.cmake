cmake_minimum_required(VERSION 3.25)
# The design's one-way dependencies, checked on every source's includes:
#   common <- plant, trajectories <- controllers, identification <- bench;  reports: its own only.
# A library may include its own headers and those of the libraries it is allowed to know.
# Of plant/, a controller knows only its nominal model (plant/actuator_model.hpp, the data sheet
# of the actuator), never the simulation (sensors, state, joint, components): what it measures
# comes as common/measurement.hpp. Plug-ins (examples/, tests/plugins/) are held to the same.
# The rule is on a file's own includes: actuator_model.hpp itself still reaches params.hpp (and
# through it the components' and sensors' parameter structs, sensor_params.hpp, not the sensors'
# simulation), because ModelParams' defaults are read from the plant's structs.
# Run by CTest: cmake -DSOURCE_DIR=... -P check_layering.cmake
set(allowed_common "common")
set(allowed_plant "common;plant")
set(allowed_trajectories "common;trajectories")
set(allowed_controllers "common;plant;trajectories;controllers")
set(allowed_identification "common;plant;identification")
set(allowed_reports "reports")
set(allowed_bench "common;plant;trajectories;controllers;identification;reports;bench")
set(allowed_examples "common;plant;trajectories;controllers")
set(allowed_plugins "common;plant;trajectories;controllers")
set(dir_examples "examples")
set(dir_plugins "tests/plugins")
# The only plant/ headers these may include (no entry: all of plant/, where plant is allowed).
set(plant_headers_controllers "actuator_model.hpp")
set(plant_headers_examples "actuator_model.hpp")
set(plant_headers_plugins "actuator_model.hpp")
set(failures "")
foreach(lib common plant trajectories controllers identification reports bench examples plugins)
  set(dir ${lib})
  if(DEFINED dir_${lib})
    set(dir ${dir_${lib}})
  endif()
  file(GLOB_RECURSE sources ${SOURCE_DIR}/${dir}/*.hpp ${SOURCE_DIR}/${dir}/*.cpp)
  foreach(f IN LISTS sources)
    file(STRINGS ${f} includes REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<]hydroarc/[a-z_]+/")
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[\"<]hydroarc/([a-z_]+)/.*" "\\1" used "${line}")
      if(NOT used IN_LIST allowed_${lib})
        file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
        string(APPEND failures "\n  ${rel}: ${lib} includes hydroarc/${used}/ (allowed: ${allowed_${lib}})")
      elseif(used STREQUAL "plant" AND DEFINED plant_headers_${lib})
        string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[\"<]hydroarc/plant/([^\">]+).*" "\\1" header "${line}")
        if(NOT header IN_LIST plant_headers_${lib})
          file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
          string(APPEND failures "\n  ${rel}: ${lib} includes hydroarc/plant/${header}, the plant's simulation "
                                 "(of plant/ only ${plant_headers_${lib}}; a measurement is hydroarc/common/measurement.hpp)")
        endif()
      endif()
    endforeach()
  endforeach()
endforeach()
if(failures)
  message(FATAL_ERROR "dependencies against the design:${failures}")
endif()

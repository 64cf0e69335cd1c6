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
# Within bench/, its layers (below). Run by CTest: cmake -DSOURCE_DIR=... -P check_layering.cmake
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
# added_effect.hpp: what a plug-in's plant effect is made of (the table, the torque's
# interface), nothing of the simulation.
set(plant_headers_controllers "actuator_model.hpp;added_effect.hpp")
set(plant_headers_examples "actuator_model.hpp;added_effect.hpp")
set(plant_headers_plugins "actuator_model.hpp;added_effect.hpp")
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
# Inside bench/, three layers, each knowing only those below it: core (one plant) <- population
# (many plants: sweep, population tuning) <- reproduce (the study end to end); the programs
# (src/programs/) and the Python module (python/) sit on top of all three. Every source of
# bench/src and every header of bench/include is in one of these folders.
set(bench_layers_core "core")
set(bench_layers_population "core;population")
set(bench_layers_reproduce "core;population;reproduce")
foreach(layer core population reproduce)
  file(GLOB_RECURSE sources ${SOURCE_DIR}/bench/include/hydroarc/bench/${layer}/* ${SOURCE_DIR}/bench/src/${layer}/*)
  foreach(f IN LISTS sources)
    file(STRINGS ${f} includes REGEX "^[ \t]*#[ \t]*include[ \t]*([\"<]hydroarc/bench/|\"[^\"]*\\.\\.)")
    foreach(line IN LISTS includes)
      file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
      if(line MATCHES "[\"<][^\">]*\\.\\.")
        string(APPEND failures "\n  ${rel}: a relative include past its folder escapes the layer rule: ${line}")
        continue()
      endif()
      if(line MATCHES "hydroarc/bench/([a-z_]+)/")
        if(NOT CMAKE_MATCH_1 IN_LIST bench_layers_${layer})
          string(APPEND failures "\n  ${rel}: bench's ${layer} layer includes hydroarc/bench/${CMAKE_MATCH_1}/ "
                                 "(allowed: ${bench_layers_${layer}})")
        endif()
      else()
        string(APPEND failures "\n  ${rel}: includes a bench header outside the layers: ${line}")
      endif()
    endforeach()
  endforeach()
endforeach()
file(GLOB bench_sources ${SOURCE_DIR}/bench/src/*)
file(GLOB bench_headers ${SOURCE_DIR}/bench/include/hydroarc/bench/*)
foreach(f IN LISTS bench_sources bench_headers)
  get_filename_component(name ${f} NAME)
  set(folders "core|population|reproduce")
  if(f IN_LIST bench_sources)
    set(folders "${folders}|programs")  # the programs have no public headers
  endif()
  if(NOT IS_DIRECTORY ${f} OR NOT name MATCHES "^(${folders})$")
    file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
    string(APPEND failures "\n  ${rel}: bench's sources sit in core/, population/, reproduce/ or programs/, its headers in "
                           "core/, population/ or reproduce/")
  endif()
endforeach()

# Above the layers' folders, bench/include holds hydroarc/bench/ and nothing else.
file(GLOB bench_include_top ${SOURCE_DIR}/bench/include/* ${SOURCE_DIR}/bench/include/hydroarc/*)
foreach(f IN LISTS bench_include_top)
  file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
  if(NOT rel MATCHES "^bench/include/hydroarc(/bench)?$")
    string(APPEND failures "\n  ${rel}: bench's headers sit in bench/include/hydroarc/bench/LAYER/")
  endif()
endforeach()

if(failures)
  message(FATAL_ERROR "dependencies against the design:${failures}")
endif()

# Unit, physics and property tests (GoogleTest, discovered by CTest), plus CLI checks.
include(GoogleTest)
# The test programs link the libraries' machine code (their fat LTO objects) without a
# link-time optimisation of their own: the same code less the cross-file inlining, linked in
# a second instead of 20-40 s each (GCC runs LTO on IR objects unless told -fno-lto). The
# programs a user runs (hydroarc, hydroarc_mpi, the Python module, the benchmarks) keep it, and
# the CLI tests and reproduce_check run those.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
add_link_options($<$<CXX_COMPILER_ID:GNU>:-fno-lto>)
add_compile_definitions(HYDROARC_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data" HYDROARC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Every temporary file of a test lives in this build tree (the tests make them under
# GoogleTest's TempDir(), which reads TEST_TMPDIR): two clones testing at once on one machine
# never meet. One variable: gtest_discover_tests would split a list of two.
set(HYDROARC_TEST_TMPDIR ${CMAKE_CURRENT_BINARY_DIR}/tmp/)
file(MAKE_DIRECTORY ${HYDROARC_TEST_TMPDIR})
function(hydroarc_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit
                       ENVIRONMENT "TEST_TMPDIR=${HYDROARC_TEST_TMPDIR}")
endfunction()

hydroarc_test(test_actuator_model hydroarc_plant Ceres::ceres)
hydroarc_test(test_plant_physics hydroarc_plant)
hydroarc_test(test_rig_effects hydroarc_plant)
hydroarc_test(test_plant_effects hydroarc_plant)
hydroarc_test(test_added_effect hydroarc_reproduce hydroarc_reports)  # a toy effect added as plant/README.md says
hydroarc_test(test_sensors hydroarc_plant)
hydroarc_test(test_trajectories hydroarc_trajectories)
hydroarc_test(test_config hydroarc_population CLI11::CLI11)
hydroarc_test(test_integration hydroarc_bench)
hydroarc_test(test_controllers hydroarc_bench Ceres::ceres)
hydroarc_test(test_new_laws hydroarc_bench)
hydroarc_test(test_identification hydroarc_bench)
hydroarc_test(test_registry hydroarc_reproduce hydroarc_reports)  # reports: the gains table's type
hydroarc_test(test_population_tuning hydroarc_population)

# The command line: bad input gives a clear message and a non-zero exit.
set(cli $<TARGET_FILE:hydroarc>)
set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
add_test(NAME cli_help COMMAND ${cli} --help)
add_test(NAME cli_subcommand_help COMMAND ${cli} simulate --help)
add_test(NAME cli_unknown_subcommand COMMAND ${cli} frobnicate)
set_tests_properties(cli_unknown_subcommand PROPERTIES PASS_REGULAR_EXPRESSION
  "unknown subcommand 'frobnicate' \\(known: config, simulate, run, sweep, sweep-merge, study, identify, tune, reproduce;")
add_test(NAME cli_unknown_subcommand_exit_code COMMAND ${cli} frobnicate)
set_tests_properties(cli_unknown_subcommand_exit_code PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli_unknown_controller COMMAND ${cli} run --set 1 --controller nosuch)
set_tests_properties(cli_unknown_controller PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli_unknown_controller_message COMMAND ${cli} run --set 1 --controller nosuch)
set_tests_properties(cli_unknown_controller_message PROPERTIES PASS_REGULAR_EXPRESSION "unknown controller 'nosuch' \\(known: arc, drc, pid, ffpid, arcpg, esobs, adrc, pfpi\\)")
add_test(NAME cli_bad_set COMMAND ${cli} run --set 7 --controller arc)
set_tests_properties(cli_bad_set PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli_config_unknown_key COMMAND ${cli} config --config ${data}/unknown_key.toml)
set_tests_properties(cli_config_unknown_key PROPERTIES PASS_REGULAR_EXPRESSION "unknown_key.toml: key 'plant.cylinder.bore_mm': unknown key")
add_test(NAME cli_config_rod_wider COMMAND ${cli} config --config ${data}/rod_wider_than_bore.toml)
set_tests_properties(cli_config_rod_wider PROPERTIES PASS_REGULAR_EXPRESSION "rod_wider_than_bore.toml: key 'plant.cylinder.rod_m': rod \\(0.05 m\\) must be narrower than the bore")
# --config twice: the one-plant gains, then a plant change on top (the later file wins); each
# value a file set is marked against the programs' defaults, the shipped population-tuned gains.
add_test(NAME cli_config_layered COMMAND ${cli} config --config ${PROJECT_SOURCE_DIR}/bench/configs/one_plant.toml
  --config ${data}/too_short_excitation.toml)
set_tests_properties(cli_config_layered PROPERTIES
  PASS_REGULAR_EXPRESSION "effective configuration of [^\n]*one_plant.toml \\+ [^\n]*too_short_excitation.toml\n.*\nk1 = 160\\.0 [^\n]*; set by the config \\(default: [0-9.]+\\)\n.*\nduration_s = 1\\.0 [^\n]*; set by the config \\(default: [0-9.]+\\)\n")
add_test(NAME cli_config_inverse_without_overlap COMMAND ${cli} study --config ${data}/inverse_without_overlap.toml --out unused)
set_tests_properties(cli_config_inverse_without_overlap PROPERTIES PASS_REGULAR_EXPRESSION "inverse_without_overlap.toml: key 'model.dead_band_inverse': an inverse needs the valve's nominal overlap")
add_test(NAME cli_config_exit_code COMMAND ${cli} config --config ${data}/rod_wider_than_bore.toml)
set_tests_properties(cli_config_exit_code PROPERTIES WILL_FAIL TRUE)
# A rig effect switched on with nonsense: refused with the file, the key and the reason.
foreach(bad IN ITEMS
    "negative_overlap|key 'plant.valve_imperfections.overlap': -0.01 is outside the admissible range \\[0, 0.3\\]"
    "precharge_above_relief|key 'plant.supply.precharge_Pa': the accumulator's precharge \\(9800000 Pa\\) must lie below the relief's cracking pressure"
    "zero_hose_stiffness|key 'plant.hoses.stiffness_Nm_rad': 0 N m/rad is outside the admissible range \\(0, 10000\\]"
    "unknown_profile|key 'plant.profile': 'bench' is not \"rig\" or \"ideal\"")
  string(REPLACE "|" ";" parts "${bad}")
  list(GET parts 0 name)
  list(GET parts 1 message)
  add_test(NAME cli_config_${name} COMMAND ${cli} config --config ${data}/${name}.toml)
  set_tests_properties(cli_config_${name} PROPERTIES PASS_REGULAR_EXPRESSION "${name}.toml: ${message}")
  add_test(NAME cli_config_${name}_exit_code COMMAND ${cli} config --config ${data}/${name}.toml)
  set_tests_properties(cli_config_${name}_exit_code PROPERTIES WILL_FAIL TRUE)
endforeach()
# An identification that cannot be done falls back to the config's θ̂(0) and says so.
add_test(NAME cli_identification_fallback COMMAND ${cli} run --set 1 --controller arc --config ${data}/too_short_excitation.toml)
set_tests_properties(cli_identification_fallback PROPERTIES PASS_REGULAR_EXPRESSION
  "identification refused \\(record too short: 1001 samples")
add_test(NAME cli_identification_fallback_runs COMMAND ${cli} run --set 1 --controller arc --config ${data}/too_short_excitation.toml)
add_test(NAME cli_simulate_bad_csv COMMAND ${cli} simulate --input ${data}/bad_volts.csv --out ${CMAKE_CURRENT_BINARY_DIR}/never.csv)
set_tests_properties(cli_simulate_bad_csv PROPERTIES PASS_REGULAR_EXPRESSION "bad_volts.csv: line 3: expected two numbers")
# tune --population: bad input is refused with the reason before anything runs.
add_test(NAME cli_tune_population_zero COMMAND ${cli} tune --controller arc --population 0)
set_tests_properties(cli_tune_population_zero PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli_tune_budget_too_small COMMAND ${cli} tune --controller arc --population 4 --budget 5)
set_tests_properties(cli_tune_budget_too_small PROPERTIES PASS_REGULAR_EXPRESSION "--budget: 5 evaluations are below the minimum of 16 for 5 axes")
add_test(NAME cli_tune_no_axes COMMAND ${cli} tune --controller drc --population 4)
set_tests_properties(cli_tune_no_axes PROPERTIES PASS_REGULAR_EXPRESSION "controller 'drc' declares no tuning grid")

# A sweep refuses bad input before it writes anything.
foreach(bad IN ITEMS
    "unknown_parameter|key 'plant.valve.natural_frequency_hz': no such parameter in the config"
    "inverted_bounds|key 'plant.valve.natural_frequency_Hz': inverted bounds: min 100 > max 50"
    "negative_log_bound|key 'plant.cylinder.leakage_m3_s_Pa': a log-uniform range needs min > 0")
  string(REPLACE "|" ";" parts "${bad}")
  list(GET parts 0 name)
  list(GET parts 1 message)
  add_test(NAME cli_sweep_${name} COMMAND ${cli} sweep --plants 2 --ranges ${data}/sweep_${name}.toml
    --out ${CMAKE_CURRENT_BINARY_DIR}/never_sweep)
  set_tests_properties(cli_sweep_${name} PROPERTIES PASS_REGULAR_EXPRESSION "sweep_${name}.toml: ${message}")
  add_test(NAME cli_sweep_${name}_exit_code COMMAND ${cli} sweep --plants 2 --ranges ${data}/sweep_${name}.toml
    --out ${CMAKE_CURRENT_BINARY_DIR}/never_sweep)
  set_tests_properties(cli_sweep_${name}_exit_code PROPERTIES WILL_FAIL TRUE)
endforeach()
add_test(NAME cli_sweep_shard_out_of_range COMMAND ${cli} sweep --plants 4 --shard 4/4 --out ${CMAKE_CURRENT_BINARY_DIR}/never_sweep)
set_tests_properties(cli_sweep_shard_out_of_range PROPERTIES PASS_REGULAR_EXPRESSION "--shard: '4/4': K = 4 must be below N = 4")
add_test(NAME cli_sweep_wrote_nothing COMMAND ${CMAKE_COMMAND} -E rm -r ${CMAKE_CURRENT_BINARY_DIR}/never_sweep)
set_tests_properties(cli_sweep_wrote_nothing PROPERTIES WILL_FAIL TRUE DEPENDS
  "cli_sweep_unknown_parameter;cli_sweep_inverted_bounds;cli_sweep_negative_log_bound;cli_sweep_shard_out_of_range")

# The MPI sweep on 2 ranks writes the bytes one process writes.
if(TARGET hydroarc_mpi)
  add_test(NAME mpi_sweep_equals_one_process COMMAND ${CMAKE_COMMAND} -DMPIEXEC=${MPIEXEC_EXECUTABLE}
    -DMPI_PROGRAM=$<TARGET_FILE:hydroarc_mpi> -DCLI=$<TARGET_FILE:hydroarc> -DDIR=${CMAKE_CURRENT_BINARY_DIR}/mpi_sweep
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_mpi_sweep.cmake)
  set_tests_properties(mpi_sweep_equals_one_process PROPERTIES TIMEOUT 300)
  add_test(NAME mpi_tune_equals_one_process COMMAND ${CMAKE_COMMAND} -DMPIEXEC=${MPIEXEC_EXECUTABLE}
    -DMPI_PROGRAM=$<TARGET_FILE:hydroarc_mpi> -DCLI=$<TARGET_FILE:hydroarc> -DDIR=${CMAKE_CURRENT_BINARY_DIR}/mpi_tune
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_mpi_tune.cmake)
  set_tests_properties(mpi_tune_equals_one_process PROPERTIES TIMEOUT 300)
endif()

# Every program's default gains are the shipped population-tuned ones (bench/configs/).
add_test(NAME cli_default_is_population_tuned COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:hydroarc>
  -DDIR=${CMAKE_CURRENT_BINARY_DIR}/default_config -DTUNED=${PROJECT_SOURCE_DIR}/bench/configs/population_tuned.toml
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_default_config.cmake)
set_tests_properties(cli_default_is_population_tuned PROPERTIES TIMEOUT 300 LABELS study)

hydroarc_test(test_oscillation hydroarc_bench)
hydroarc_test(test_limit_cycles hydroarc_bench)
hydroarc_test(test_study hydroarc_bench)
hydroarc_test(test_sweep hydroarc_population hydroarc_reports)
hydroarc_test(test_claims hydroarc_reports)
hydroarc_test(test_tuning_spread hydroarc_reports)
hydroarc_test(test_dead_band hydroarc_population hydroarc_reports)
hydroarc_test(test_valve_overlap hydroarc_population)
hydroarc_test(test_no_allocation hydroarc_bench)

# The whole pipeline of `make reproduce`, with the claims check: a change that breaks one of
# the paper's bounds, or the report, or a figure, fails CI here.
add_test(NAME reproduce_check COMMAND ${cli} reproduce --out ${CMAKE_BINARY_DIR}/reproduce_test --check --threads 2)
set_tests_properties(reproduce_check PROPERTIES LABELS study FIXTURES_SETUP reproduced TIMEOUT 600)
add_test(NAME reproduce_outputs COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_BINARY_DIR}/reproduce_test
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_report.cmake)
set_tests_properties(reproduce_outputs PROPERTIES LABELS study FIXTURES_REQUIRED reproduced)

# plant/README.md carries the parameter table the code prints: they must not drift apart.
add_test(NAME plant_readme_table COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:hydroarc>
  -DREADME=${PROJECT_SOURCE_DIR}/plant/README.md -P ${CMAKE_CURRENT_SOURCE_DIR}/check_readme_table.cmake)

# Plug-ins: an example built against the installed package, and the ones the program refuses.
# The example's source is built in the tree too, for the Python tests. Each exports only its
# entry points, as examples/sliding_mode/CMakeLists.txt does.
foreach(name duplicate_name other_version not_a_plugin null_info smc gas_strut effect_key_taken)
  if(name STREQUAL "smc")
    add_library(test_plugin_${name} MODULE ${PROJECT_SOURCE_DIR}/examples/sliding_mode/sliding_mode.cpp)
  else()
    add_library(test_plugin_${name} MODULE plugins/${name}.cpp)
  endif()
  target_link_libraries(test_plugin_${name} PRIVATE hydroarc_controllers)
  set_target_properties(test_plugin_${name} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(test_plugin_${name} PRIVATE -Wl,--exclude-libs,ALL)
endforeach()
foreach(bad IN ITEMS
    "duplicate_name|controller 'pid': the name is already registered"
    "other_version|built against hydroarc 0.0.9 \\(interface 0123456789abcdef\\), this is hydroarc ${PROJECT_VERSION}"
    "not_a_plugin|not a hydroarc plug-in"
    "null_info|its hydroarc_plugin_info returned a null version"
    "effect_key_taken|added effect 'hoses': \\[plant.hoses\\] is taken")
  string(REPLACE "|" ";" parts "${bad}")
  list(GET parts 0 name)
  list(GET parts 1 message)
  # Each its own --out: a study holds its directory's lock, and CTest runs these side by side.
  add_test(NAME cli_plugin_${name} COMMAND ${cli} study --traces none --no-identify --plugin $<TARGET_FILE:test_plugin_${name}>
    --out ${CMAKE_CURRENT_BINARY_DIR}/never_study_${name})
  set_tests_properties(cli_plugin_${name} PROPERTIES PASS_REGULAR_EXPRESSION
    "plug-in [^ ]*test_plugin_${name}.so: ${message}")
  add_test(NAME cli_plugin_${name}_exit_code COMMAND ${cli} study --traces none --no-identify
    --plugin $<TARGET_FILE:test_plugin_${name}> --out ${CMAKE_CURRENT_BINARY_DIR}/never_study_${name}_exit_code)
  set_tests_properties(cli_plugin_${name}_exit_code PROPERTIES WILL_FAIL TRUE)
endforeach()
# The same plug-ins loaded into test_added_effect's own process (all or none, the joint).
target_compile_definitions(test_added_effect PRIVATE
  HYDROARC_PLUGIN_GAS_STRUT="$<TARGET_FILE:test_plugin_gas_strut>"
  HYDROARC_PLUGIN_EFFECT_KEY_TAKEN="$<TARGET_FILE:test_plugin_effect_key_taken>")
add_dependencies(test_added_effect test_plugin_gas_strut test_plugin_effect_key_taken)
# A plant effect from a plug-in: its table printed, configured, refused out of range, and felt
# by the joint (a run with the strut on differs from one with it off); unknown without --plugin.
add_test(NAME cli_plugin_effect COMMAND ${CMAKE_COMMAND} -DCLI=${cli} -DPLUGIN=$<TARGET_FILE:test_plugin_gas_strut>
  -DDIR=${CMAKE_CURRENT_BINARY_DIR}/plugin_effect -P ${CMAKE_CURRENT_SOURCE_DIR}/plugins/check_plugin_effect.cmake)
add_test(NAME cli_plugin_missing COMMAND ${cli} run --set 1 --controller arc --plugin ${CMAKE_CURRENT_BINARY_DIR}/no_such.so)
set_tests_properties(cli_plugin_missing PROPERTIES PASS_REGULAR_EXPRESSION "plug-in [^ ]*no_such.so: cannot be loaded \\(")
# A truncated copy of a real plug-in: refused before dlopen (which died of SIGBUS on it).
add_test(NAME cli_plugin_truncated COMMAND ${CMAKE_COMMAND} -DCLI=${cli} -DPLUGIN=$<TARGET_FILE:test_plugin_smc>
  -DDIR=${CMAKE_CURRENT_BINARY_DIR}/plugin_truncated -P ${CMAKE_CURRENT_SOURCE_DIR}/plugins/check_truncated.cmake)
# The example of examples/sliding_mode: install this build, build the example against the
# installed package in a fresh CMake project, load it into the installed program's reproduce.
if(NOT HYDROARC_SANITIZE)  # the installed libraries would carry the sanitizers into a plain build
add_test(NAME plugin_example_against_installed_package COMMAND ${CMAKE_COMMAND}
  -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/plugin_example
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_plugin_example.cmake)
set_tests_properties(plugin_example_against_installed_package PROPERTIES LABELS study TIMEOUT 600)
endif()

# The Python module's tests (pytest), where the module was built.
if(TARGET hydroarc_python)
  add_test(NAME python_tests COMMAND ${HYDROARC_PYTHON} -m pytest -q -s -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_tests PROPERTIES LABELS unit ENVIRONMENT
    "PYTHONPATH=${HYDROARC_PYTHON_MODULE_DIR};HYDROARC_CLI=$<TARGET_FILE:hydroarc>;HYDROARC_PLUGIN_SMC=$<TARGET_FILE:test_plugin_smc>;HYDROARC_PLUGIN_DUPLICATE=$<TARGET_FILE:test_plugin_duplicate_name>;HYDROARC_PLUGIN_NULL_INFO=$<TARGET_FILE:test_plugin_null_info>")
endif()

# The libraries' one-way dependencies (README "Layout"), on every source's includes.
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
set_tests_properties(layering PROPERTIES LABELS unit)
# The check itself: each tree of tests/layering_fixtures/ plants one violation, which the check
# must refuse by name (a check that passes everything would pass the real tree too).
set(layering_fixtures
  "core_includes_population|bench's core layer includes hydroarc/bench/population/"
  "controller_includes_sensors|controllers includes hydroarc/plant/sensors\\.hpp, the plant's simulation"
  "plant_includes_controllers|plant includes hydroarc/controllers/"
  "stray_bench_source|bench/src/planted\\.cpp: bench's sources sit in core/"
  "relative_include|a relative include past its folder escapes the layer rule")
foreach(fixture IN LISTS layering_fixtures)
  string(REPLACE "|" ";" parts "${fixture}")
  list(GET parts 0 tree)
  list(GET parts 1 reason)
  add_test(NAME layering_refuses_${tree} COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/layering_fixtures/${tree} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
  # PASS_REGULAR_EXPRESSION stands for the exit code: the refusal must name its reason.
  set_tests_properties(layering_refuses_${tree} PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "${reason}")
endforeach()

# Hostile input (issue 21): an integer out of its range, a TOML file nested too deep or too
# large, are refused with exit 2, the accepted range or the line, and nothing written.
# ARGS separated by '|'; DEEP makes FILE first (check_refused.cmake), 50000 levels deep.
set(hostile ${CMAKE_CURRENT_BINARY_DIR}/hostile)
function(hydroarc_refused name expect args)
  cmake_parse_arguments(R "" "DEEP;FILE;NEVER" "" ${ARGN})
  add_test(NAME cli_refused_${name} COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:hydroarc> "-DARGS=${args}"
    "-DEXPECT=${expect}" -DDEEP=${R_DEEP} -DLEVELS=50000 -DFILE=${R_FILE} -DNEVER=${R_NEVER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_refused.cmake)
endfunction()
set(int64 "9223372036854775807")
hydroarc_refused(plants_2_64 "--plants: '18446744073709551616' is not an integer in \\[1, ${int64}\\]"
  "sweep|--plants|18446744073709551616|--out|${hostile}/never_plants" NEVER ${hostile}/never_plants)
hydroarc_refused(plants_negative "--plants: '-1' is not an integer in \\[1, ${int64}\\]"
  "sweep|--plants=-1|--out|${hostile}/never_plants" NEVER ${hostile}/never_plants)
hydroarc_refused(seed_2_63 "--seed: '9223372036854775808' is not an integer in \\[0, ${int64}\\]"
  "sweep|--plants|1|--seed|9223372036854775808|--out|${hostile}/never_seed" NEVER ${hostile}/never_seed)
hydroarc_refused(threads "--threads: '100000' is not an integer in \\[0, 1024\\]"
  "sweep|--plants|1|--threads|100000|--out|${hostile}/never_threads" NEVER ${hostile}/never_threads)
hydroarc_refused(shard_n_2_64 "--shard N: '18446744073709551616' is not an integer in \\[1, ${int64}\\]"
  "sweep|--plants|4|--shard|0/18446744073709551616|--out|${hostile}/never_shard" NEVER ${hostile}/never_shard)
hydroarc_refused(set "--set: '5' is not an integer in \\[1, 4\\]" "run|--set|5|--controller|arc")
hydroarc_refused(replay_plant "--plant: '18446744073709551616' is not an integer in \\[0, ${int64}\\]"
  "run|--sweep|${data}|--plant|18446744073709551616|--set|1|--controller|arc")
hydroarc_refused(replay_without_plant "--sweep requires --plant" "run|--sweep|${data}|--set|1|--controller|arc")
hydroarc_refused(population "--population: '100001' is not an integer in \\[1, 100000\\]"
  "tune|--controller|arc|--population|100001")
hydroarc_refused(budget "--budget: '18446744073709551616' is not an integer in \\[0, ${int64}\\]"
  "tune|--controller|arc|--population|4|--budget|18446744073709551616")
hydroarc_refused(tune_seed "--seed: '-1' is not an integer in \\[0, ${int64}\\]"
  "tune|--controller|arc|--population|4|--seed=-1")
hydroarc_refused(study_threads "--threads: '4294967296' is not an integer in \\[0, 1024\\]"
  "study|--threads|4294967296|--out|${hostile}/never_study" NEVER ${hostile}/never_study)
hydroarc_refused(sweep_plants "--sweep-plants: '1.5' is not an integer in \\[0, ${int64}\\]"
  "reproduce|--sweep-plants|1.5|--out|${hostile}/never_reproduce" NEVER ${hostile}/never_reproduce)
foreach(deep header dotted inline)
  hydroarc_refused(config_deep_${deep} "deep_${deep}.toml: line 1: nested deeper than 128 levels"
    "config|--config|${hostile}/deep_${deep}.toml" DEEP ${deep} FILE ${hostile}/deep_${deep}.toml)
endforeach()
hydroarc_refused(ranges_deep "ranges_deep.toml: line 1: nested deeper than 128 levels"
  "sweep|--plants|1|--ranges|${hostile}/ranges_deep.toml|--out|${hostile}/never_ranges"
  DEEP dotted FILE ${hostile}/ranges_deep.toml NEVER ${hostile}/never_ranges)
hydroarc_refused(identified_deep "identified_deep.toml: line 1: nested deeper than 128 levels"
  "run|--set|1|--controller|pid|--identified|${hostile}/identified_deep.toml"
  DEEP header FILE ${hostile}/identified_deep.toml)
hydroarc_refused(sweep_toml_deep "sweep.toml: line 1: nested deeper than 128 levels"
  "run|--sweep|${hostile}/deep_sweep|--plant|0|--set|1|--controller|arc"
  DEEP header FILE ${hostile}/deep_sweep/sweep.toml)
hydroarc_refused(config_too_big "big.toml: more than the 16 MiB a TOML file may have"
  "config|--config|${hostile}/big.toml" DEEP big FILE ${hostile}/big.toml)
if(TARGET hydroarc_mpi)  # its option definitions are those of hydroarc (CLI11's own exit code on rank 0)
  add_test(NAME cli_refused_mpi_plants COMMAND $<TARGET_FILE:hydroarc_mpi> sweep --plants 18446744073709551616
    --out ${hostile}/never_mpi)
  set_tests_properties(cli_refused_mpi_plants PROPERTIES PASS_REGULAR_EXPRESSION
    "--plants: '18446744073709551616' is not an integer in \\[1, ${int64}\\]")
  add_test(NAME cli_refused_mpi_budget COMMAND $<TARGET_FILE:hydroarc_mpi> tune --controller arc --population 4
    --budget 18446744073709551616)
  set_tests_properties(cli_refused_mpi_budget PROPERTIES PASS_REGULAR_EXPRESSION
    "--budget: '18446744073709551616' is not an integer in \\[0, ${int64}\\]")
endif()

# How outputs are written (issue 21): a device node or a FIFO as --out is refused and kept, a
# directory held by another hydroarc is refused, a full disk leaves nothing empty or partial.
hydroarc_test(test_outputs hydroarc_population hydroarc_reports)
# Standard output is an output too: a full one fails the command (/dev/full: ENOSPC).
add_test(NAME cli_stdout_full COMMAND sh -c "'$<TARGET_FILE:hydroarc>' config > /dev/full")
set_tests_properties(cli_stdout_full PROPERTIES PASS_REGULAR_EXPRESSION
  "hydroarc: error: cannot write to standard output: No space left on device")
add_test(NAME cli_stdout_full_exit_code COMMAND sh -c "'$<TARGET_FILE:hydroarc>' config > /dev/full")
set_tests_properties(cli_stdout_full_exit_code PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli_outputs_refused COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:hydroarc>
  -DDIR=${CMAKE_CURRENT_BINARY_DIR}/outputs_refused -P ${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.cmake)
add_test(NAME cli_killed_runs_leave_whole_files COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:hydroarc>
  -DDIR=${CMAKE_CURRENT_BINARY_DIR}/killed_runs -P ${CMAKE_CURRENT_SOURCE_DIR}/check_killed_runs.cmake)
set_tests_properties(cli_killed_runs_leave_whole_files PROPERTIES LABELS study TIMEOUT 300)
add_test(NAME cli_sweep_full_disk COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:hydroarc>
  -DDIR=${CMAKE_CURRENT_BINARY_DIR}/full_disk -P ${CMAKE_CURRENT_SOURCE_DIR}/check_full_disk.cmake)
# A sweep per page of the disk: long in a Debug or sanitized build (about 10 s in Release).
set_tests_properties(cli_sweep_full_disk PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: " LABELS study TIMEOUT 900)

# Issue 21: a sweep whose draws are all refused fails with the causes and writes nothing;
# bounds that draw inf are refused when the ranges are read; a replay with another build of
# a plug-in than the sweep's is refused.
hydroarc_refused(sweep_no_valid_plant "sweep: no valid plant among 2: 2 refused: plant.sampling.delay_s \\(2\\)"
  "sweep|--plants|2|--ranges|${data}/sweep_every_draw_refused.toml|--out|${hostile}/never_sweep_invalid"
  NEVER ${hostile}/never_sweep_invalid)
hydroarc_refused(sweep_infinite_draws
  "sweep_infinite_draws.toml: key 'plant.cylinder.leakage_m3_s_Pa': \\[5e-324, 1e-12\\] draws non-finite values"
  "sweep|--plants|2|--ranges|${data}/sweep_infinite_draws.toml|--out|${hostile}/never_sweep_infinite"
  NEVER ${hostile}/never_sweep_infinite)
add_test(NAME cli_sweep_replay_other_plugin_build COMMAND ${CMAKE_COMMAND} -DCLI=${cli}
  -DPLUGIN=$<TARGET_FILE:test_plugin_smc> -DDIR=${CMAKE_CURRENT_BINARY_DIR}/sweep_replay_plugin
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_sweep_replay_plugin.cmake)
set_tests_properties(cli_sweep_replay_other_plugin_build PROPERTIES TIMEOUT 300)

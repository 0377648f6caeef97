find_package(GTest REQUIRED)
include(GoogleTest)

function(fathom_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE fathom_sim GTest::gtest GTest::gtest_main Threads::Threads)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    FATHOM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    FATHOM_BINARY_DIR="${CMAKE_BINARY_DIR}"
    FATHOM_PLUGIN_DIR="${FATHOM_PLUGIN_OUTPUT_DIR}"
    FATHOM_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/test_plugins")
  add_dependencies(${name} ${FATHOM_PLUGINS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# Deliberately broken plugins for the host tests, kept out of the search path.
function(fathom_test_plugin name)
  fathom_add_plugin(${name} ${ARGN})
  set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/test_plugins")
endfunction()
fathom_test_plugin(test_abi_mismatch sim/plugins/abi_mismatch.cc)
fathom_test_plugin(test_size_mismatch sim/plugins/size_mismatch.cc)
fathom_test_plugin(test_abi_v1 sim/plugins/abi_v1.cc)
fathom_test_plugin(test_abi_v2 sim/plugins/abi_v2.cc)
fathom_test_plugin(test_seed_no_reset sim/plugins/seed_no_reset.cc)
add_library(test_no_entry MODULE sim/plugins/no_entry.cc)
set_target_properties(test_no_entry PROPERTIES PREFIX "" OUTPUT_NAME "fathom_test_no_entry"
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/test_plugins")
fathom_test_plugin(test_probe sim/plugins/probe.cc)
fathom_test_plugin(test_constant_ctrl sim/plugins/constant_ctrl.cc)
fathom_test_plugin(test_wrong_potential sim/plugins/wrong_potential.cc)

fathom_test(test_fossen_math math/test_fossen_math.cc)
fathom_test(test_frames sim/test_frames.cc)
fathom_test(test_world_loader sim/test_world_loader.cc)
fathom_test(test_vehicle_model sim/test_vehicle_model.cc)
fathom_test(test_plugin_host sim/test_plugin_host.cc)
fathom_test(test_model_state sim/test_model_state.cc)
fathom_test(test_csv_log sim/test_csv_log.cc)
# Issue 17: a plugin's descriptor is released with its library (1,000 loads of a world, flat memory).
fathom_test(test_plugin_lifetime sim/test_plugin_lifetime.cc)
target_link_libraries(test_plugin_lifetime PRIVATE ${CMAKE_DL_LIBS})
fathom_test(test_contact sim/test_contact.cc)
# Issue 18: a step allocates nothing (counting operator new/delete and malloc in this binary).
fathom_test(test_step_allocations sim/test_step_allocations.cc)
fathom_test(test_divisible sim/test_divisible.cc)
fathom_test(test_input_files sim/test_input_files.cc)
fathom_test_plugin(test_nan_ctrl sim/plugins/nan_ctrl.cc)
fathom_test_plugin(test_nan_env sim/plugins/nan_env.cc)
fathom_test(test_output_checks sim/test_output_checks.cc)
add_dependencies(test_output_checks test_nan_ctrl test_nan_env)
# The energy ledger (issue 12 part 3): hand calculations, a too-large step, a broken plugin, determinism, summary.json.
fathom_test(test_energy_ledger sim/test_energy_ledger.cc)
add_dependencies(test_energy_ledger test_wrong_potential fathom)
target_compile_definitions(test_energy_ledger PRIVATE FATHOM_EXE="$<TARGET_FILE:fathom>")
target_link_libraries(test_energy_ledger PRIVATE nlohmann_json::nlohmann_json)
# The integrators against an independent reference (GSL rk8pd; tests/support/reference_6dof.h), issue 12.
find_package(GSL REQUIRED)
fathom_test(test_integrator sim/test_integrator.cc)
target_link_libraries(test_integrator PRIVATE GSL::gsl PkgConfig::TINYXML2)
# One unit-test file per plugin: tests/plugins/test_<name>.cc, tests/controllers/test_<name>.cc
# (listed: a missing file is a configure error).
foreach(p IN ITEMS scripted_wrench hydrodynamics restoring current disturbance thrusters state_sensor metrics)
  fathom_test(test_${p} plugins/test_${p}.cc)
endforeach()
foreach(p IN ITEMS pid smc_simple smc_improved references static_allocation qp_allocation los aguiar romulo path)
  fathom_test(test_${p} controllers/test_${p}.cc)
endforeach()
fathom_test(test_run_world integration/test_run_world.cc)
fathom_test(test_closed_loop integration/test_closed_loop.cc)
add_dependencies(test_plugin_host test_abi_mismatch test_size_mismatch test_abi_v1 test_abi_v2 test_no_entry test_probe test_constant_ctrl)
add_dependencies(test_run_world test_probe test_constant_ctrl fathom)
target_compile_definitions(test_run_world PRIVATE FATHOM_EXE="$<TARGET_FILE:fathom>")

# The layer order of the tree (tests/layering_test.py): SDK < sim < {plugins, controllers},
# sim < render, sysid < app, checked on every #include outside tests/ and bench/;
# the self-check plants a violation of each rule and expects it reported.
add_test(NAME layering COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/layering_test.py --root ${CMAKE_SOURCE_DIR})
add_test(NAME layering_self_check COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/layering_test.py --self-check)

# The CLI end to end: exit codes, output files, determinism.
add_test(NAME cli_end_to_end
  COMMAND ${CMAKE_COMMAND} -E env FATHOM=$<TARGET_FILE:fathom> SRC=${CMAKE_SOURCE_DIR}
          bash ${CMAKE_SOURCE_DIR}/tests/integration/cli_test.sh)
# `fathom identify` end to end: outputs, the URDF copy, overwrite protection, bad input.
add_test(NAME identify_cli
  COMMAND ${CMAKE_COMMAND} -E env FATHOM=$<TARGET_FILE:fathom> SRC=${CMAKE_SOURCE_DIR}
          bash ${CMAKE_SOURCE_DIR}/tests/integration/identify_test.sh)
# `fathom plot` end to end: the figures of a run, two runs overlaid, --columns, bad input.
add_test(NAME plot_cli
  COMMAND ${CMAKE_COMMAND} -E env FATHOM=$<TARGET_FILE:fathom> SRC=${CMAKE_SOURCE_DIR}
          bash ${CMAKE_SOURCE_DIR}/tests/integration/plot_test.sh)
# The SDK as a user sees it: install, build examples/depth_pd out of tree, load it.
add_test(NAME example_plugin_out_of_tree
  COMMAND ${CMAKE_COMMAND} -E env FATHOM_BUILD=${CMAKE_BINARY_DIR} SRC=${CMAKE_SOURCE_DIR}
          CMAKE=${CMAKE_COMMAND} bash ${CMAKE_SOURCE_DIR}/tests/integration/example_plugin_test.sh)
set_tests_properties(example_plugin_out_of_tree PROPERTIES TIMEOUT 600)
# An installed fathom stands alone: a moved copy of the prefix runs the installed worlds, resolves
# models by name, and (strace) opens nothing in the source or build tree.
add_test(NAME install_tree_standalone
  COMMAND ${CMAKE_COMMAND} -E env FATHOM_BUILD=${CMAKE_BINARY_DIR} SRC=${CMAKE_SOURCE_DIR}
          CMAKE=${CMAKE_COMMAND} bash ${CMAKE_SOURCE_DIR}/tests/integration/install_tree_test.sh)
set_tests_properties(install_tree_standalone PROPERTIES TIMEOUT 600)

# `fathom bench --quick --json` (issue 18): its JSON's structure, every ratio finite and positive (no timing asserted).
add_test(NAME bench_cli
  COMMAND ${CMAKE_COMMAND} -E env FATHOM=$<TARGET_FILE:fathom>
          /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/integration/bench_cli_test.py)
set_tests_properties(bench_cli PROPERTIES TIMEOUT 300)

# Every thesis experiment world loads and runs (2 simulated seconds each).
add_test(NAME thesis_worlds
  COMMAND bash ${CMAKE_SOURCE_DIR}/tests/integration/thesis_worlds_test.sh $<TARGET_FILE:fathom> ${CMAKE_SOURCE_DIR}/worlds/thesis)
# The thesis's claims that hold in fathom, from the computed metrics (full-length E5-E9 runs).
add_test(NAME thesis_claims
  COMMAND bash ${CMAKE_SOURCE_DIR}/tests/integration/thesis_claims_test.sh $<TARGET_FILE:fathom> ${CMAKE_SOURCE_DIR}/worlds/thesis)
set_tests_properties(thesis_claims PROPERTIES TIMEOUT 600)
# Bad input files and values through the CLI (special files, empty paths, link
# loops, dropped URDF elements, overlaps, hex floats, long runs): exit 2 and the message.
add_test(NAME bad_inputs_cli
  COMMAND ${CMAKE_COMMAND} -E env FATHOM=$<TARGET_FILE:fathom> SRC=${CMAKE_SOURCE_DIR}
          bash ${CMAKE_SOURCE_DIR}/tests/integration/bad_inputs_test.sh)

# Nothing lost, nothing silent (issues 17 and 19): --force and the run directory's marker and manifest,
# a full filesystem, SIGINT/SIGTERM/SIGKILL, and plugins that crash, throw 42, hang or call exit(0).
fathom_test_plugin(test_misbehave sim/plugins/misbehave.cc)
if(FATHOM_SANITIZE)
  # Its null store, division by zero and stack overflow are the faults under
  # test, for fathom's crash handler: not instrumented, so UBSan and ASan do
  # not report them first (the rest of the process is).
  target_compile_options(test_misbehave PRIVATE -fno-sanitize=all)
endif()
add_test(NAME output_safety
  COMMAND ${CMAKE_COMMAND} -E env FATHOM=$<TARGET_FILE:fathom> SRC=${CMAKE_SOURCE_DIR}
          TEST_PLUGINS=${CMAKE_BINARY_DIR}/test_plugins
          /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/integration/output_safety_test.py)
set_tests_properties(output_safety PROPERTIES TIMEOUT 600)

# UBSan on one file in every build: QpAllocator's assignment (issue 17, the sanitizer build's finding).
add_executable(test_qp_allocator_ubsan controllers/qp_allocator_ubsan.cc)
target_link_libraries(test_qp_allocator_ubsan PRIVATE fathom_sdk)
target_compile_options(test_qp_allocator_ubsan PRIVATE -O1 -fsanitize=undefined -fno-sanitize-recover=undefined)
target_link_options(test_qp_allocator_ubsan PRIVATE -fsanitize=undefined)
add_test(NAME qp_allocator_ubsan COMMAND test_qp_allocator_ubsan)

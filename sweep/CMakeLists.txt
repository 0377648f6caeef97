# Sweeps (docs/sweeps.md): plans of many runs from a sweep file, run here or on
# Slurm, collected into one table with plots. Added by the top-level
# CMakeLists.txt after render/ (it draws its plots with fathom_render).
find_package(GSL REQUIRED)  # Debian libgsl-dev: Phi^-1 and Student's t quantiles

add_library(fathom_sweep STATIC
  collect.cc
  compare.cc
  csv_table.cc
  design.cc
  local_runner.cc
  plan.cc
  run_state.cc
  slurm.cc
  stats.cc
  sweep_spec.cc
  worker.cc)
fathom_layer(fathom_sweep sweep PUBLIC)  # "sweep/..."; sim and render come with fathom_render
target_link_libraries(fathom_sweep
  PUBLIC fathom_render
  PRIVATE GSL::gsl PkgConfig::TINYXML2 nlohmann_json::nlohmann_json)
target_compile_definitions(fathom_sweep PRIVATE FATHOM_VERSION="${PROJECT_VERSION}")
target_compile_options(fathom_sweep PRIVATE -Wall -Wextra)

# The CLI's `fathom sweep` (app/sweep_command.cc).
target_link_libraries(fathom PRIVATE fathom_sweep)

if(FATHOM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  foreach(t sweep_spec sweep_plan sweep_stats sweep_run)
    fathom_test(test_${t} ${CMAKE_SOURCE_DIR}/tests/sweep/test_${t}.cc)
    target_link_libraries(test_${t} PRIVATE fathom_sweep nlohmann_json::nlohmann_json GSL::gsl)
    add_dependencies(test_${t} fathom)
    target_compile_definitions(test_${t} PRIVATE FATHOM_EXE="$<TARGET_FILE:fathom>")
  endforeach()
  target_link_libraries(test_sweep_run PRIVATE util)  # forkpty: the progress line on a terminal
  add_dependencies(test_sweep_run test_misbehave)     # runs that crash their worker
  # The real Slurm test: its own munged, slurmctld and slurmd in a temporary
  # folder, stopped by pid whatever happens; fails (never skips) without
  # slurm-wlm and munge (scripts/setup.sh installs them).
  add_test(NAME sweep_slurm COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/integration/sweep_slurm_test.py
           $<TARGET_FILE:fathom> ${CMAKE_SOURCE_DIR})
  set_tests_properties(sweep_slurm PROPERTIES TIMEOUT 600 FAIL_REGULAR_EXPRESSION "FAIL:")
endif()

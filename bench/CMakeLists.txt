# Benchmarks (Google Benchmark: Debian's libbenchmark-dev). Run from the build
# folder: bin/bench_allocation (docs/controllers/allocation.md reads its output).
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found (apt-get install libbenchmark-dev): benchmarks are not built")
  return()
endif()

add_executable(bench_allocation bench_allocation.cc)
target_link_libraries(bench_allocation PRIVATE fathom_sim benchmark::benchmark)
target_compile_definitions(bench_allocation PRIVATE
  FATHOM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  FATHOM_PLUGIN_DIR="${FATHOM_PLUGIN_OUTPUT_DIR}")
# GCC 12 warns inside Eigen's triangular products (a known false positive).
target_compile_options(bench_allocation PRIVATE -Wall -Wextra -Wno-maybe-uninitialized)
# T and the thrust limits come from the URDF through the thrusters plugin.
add_dependencies(bench_allocation thrusters)

# The physics step against a bare Bullet step measured in the same run.
add_executable(bench_step bench_step.cc)
target_link_libraries(bench_step PRIVATE fathom_sim benchmark::benchmark)
target_compile_definitions(bench_step PRIVATE
  FATHOM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  FATHOM_PLUGIN_DIR="${FATHOM_PLUGIN_OUTPUT_DIR}")
add_dependencies(bench_step ${FATHOM_PLUGINS})

# Rendering frames per second end to end, with the draw / read-back / encode breakdown.
add_executable(bench_render bench_render.cc)
target_link_libraries(bench_render PRIVATE fathom_render fathom_sim benchmark::benchmark)
target_compile_definitions(bench_render PRIVATE
  FATHOM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  FATHOM_PLUGIN_DIR="${FATHOM_PLUGIN_OUTPUT_DIR}")
add_dependencies(bench_render scripted_wrench hydrodynamics restoring)

# `fathom identify` (coupled 3-DOF, 180 s at 50 Hz) against one model pass over
# the same log; the log is made by running the fathom binary on a sysid world.
add_executable(bench_identify bench_identify.cc)
target_link_libraries(bench_identify PRIVATE fathom_sysid benchmark::benchmark)
target_include_directories(bench_identify PRIVATE ${CMAKE_SOURCE_DIR}/tests)  # support/foreign_log.h
target_compile_definitions(bench_identify PRIVATE
  FATHOM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  FATHOM_EXE="$<TARGET_FILE:fathom>")
target_compile_options(bench_identify PRIVATE -Wall -Wextra)
add_dependencies(bench_identify fathom ${FATHOM_PLUGINS})

# The metrics plugin's memory over a 24-hour simulated mission with a step
# response open all day: saved state and resident memory after 1 h, 6 h, 24 h.
add_executable(bench_metrics_memory bench_metrics_memory.cc)
target_link_libraries(bench_metrics_memory PRIVATE fathom_sim benchmark::benchmark)
target_compile_definitions(bench_metrics_memory PRIVATE
  FATHOM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  FATHOM_PLUGIN_DIR="${FATHOM_PLUGIN_OUTPUT_DIR}")
add_dependencies(bench_metrics_memory references metrics)
# Foreign logs (tests/support/foreign_log.h: an RK4 of the Fossen models that is
# not fathom's) for `fathom identify`, and the per-structure timing and
# interval-coverage study on them (docs/sysid.md).
add_executable(make_foreign_log make_foreign_log.cc)
target_include_directories(make_foreign_log PRIVATE ${CMAKE_SOURCE_DIR}/tests)
add_executable(identify_coverage identify_coverage.cc)
target_include_directories(identify_coverage PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(identify_coverage PRIVATE fathom_sysid)
target_compile_definitions(identify_coverage PRIVATE FATHOM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

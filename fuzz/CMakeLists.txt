# libFuzzer targets (-DFATHOM_FUZZ=ON with clang, in a build directory of its
# own: scripts/fuzz.sh). Everything in that build, fathom_sim and the plugins
# included, is compiled with ASan, UBSan and libFuzzer's coverage.
set(FATHOM_FUZZ_TARGETS fuzz_world fuzz_urdf fuzz_identify_csv fuzz_plugin_params fuzz_sweep)
# The log and thruster readers of sysid without the Ceres problems.
add_library(fathom_fuzz_sysid STATIC
  ${CMAKE_SOURCE_DIR}/sysid/log_data.cc
  ${CMAKE_SOURCE_DIR}/sysid/structure.cc
  ${CMAKE_SOURCE_DIR}/sysid/thruster_wrench.cc)
fathom_layer(fathom_fuzz_sysid sysid PUBLIC)
target_link_libraries(fathom_fuzz_sysid PUBLIC fathom_sim PRIVATE PkgConfig::TINYXML2)
foreach(t IN LISTS FATHOM_FUZZ_TARGETS)
  add_executable(${t} ${t}.cc)
  target_link_libraries(${t} PRIVATE fathom_sim fathom_fuzz_sysid PkgConfig::TINYXML2)
  target_compile_definitions(${t} PRIVATE FATHOM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  add_dependencies(${t} ${FATHOM_PLUGINS})
endforeach()
target_link_libraries(fuzz_sweep PRIVATE fathom_sweep)  # the sweep file reader and the plan
add_custom_target(fuzzers DEPENDS ${FATHOM_FUZZ_TARGETS})

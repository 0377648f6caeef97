cmake_minimum_required(VERSION 3.16)
project(fathom VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FATHOM_BUILD_TESTS "Build the tests" ON)
option(FATHOM_BUILD_BENCH "Build the benchmarks" ON)
# libFuzzer targets (fuzz/, scripts/fuzz.sh): clang only, in a build directory
# of its own, since everything in it is compiled with ASan, UBSan and coverage.
option(FATHOM_FUZZ "Build the libFuzzer targets (clang; own build directory)" OFF)
if(FATHOM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FATHOM_FUZZ needs clang (CXX=clang++ CC=clang cmake -DFATHOM_FUZZ=ON ...)")
  endif()
  add_compile_options(-g -fno-omit-frame-pointer -fsanitize=address,undefined,fuzzer-no-link
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
# AddressSanitizer + UndefinedBehaviorSanitizer for everything (the CLI, the
# plugins, the tests), in its own build folder: .ci/run builds build-asan with
# it and runs the test suite there, leaks suppressed only inside third-party
# libraries (.ci/lsan.supp). Any UB report halts (-fno-sanitize-recover). The
# Python module is left out: it would need libasan preloaded into python3.
option(FATHOM_SANITIZE "Build with -fsanitize=address,undefined (build-asan)" OFF)
if(FATHOM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
set(FATHOM_INSTALL_PLUGIN_DIR "${CMAKE_INSTALL_LIBDIR}/fathom/plugins")
set(FATHOM_PLUGIN_OUTPUT_DIR "${CMAKE_BINARY_DIR}/plugins")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${FATHOM_PLUGIN_OUTPUT_DIR}")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# --- Dependencies (Debian packages; scripts/setup.sh installs them).
find_package(PkgConfig REQUIRED)
# Bullet must be the double-precision build: mixing it with the float build is
# a silent ABI error, so refuse anything that does not define BT_USE_DOUBLE_PRECISION.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
if(NOT BULLET_CFLAGS MATCHES "BT_USE_DOUBLE_PRECISION")
  message(FATAL_ERROR "bullet-float64 found (${BULLET_CFLAGS}) but it does not define BT_USE_DOUBLE_PRECISION: "
                      "fathom needs Debian's double-precision Bullet (libbullet-dev).")
endif()
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# --- SDK: the plugin ABI and its header-only C++ wrapper.
add_library(fathom_sdk INTERFACE)
add_library(fathom::sdk ALIAS fathom_sdk)
target_include_directories(fathom_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fathom_sdk INTERFACE $<BUILD_INTERFACE:Eigen3::Eigen>)
set_target_properties(fathom_sdk PROPERTIES EXPORT_NAME sdk)
include(cmake/FathomPlugin.cmake)
# Include roots per layer (sim, render, sysid, app, plugins, controllers):
# a target sees only the layers it links, so a reach-in does not compile.
include(cmake/FathomLayers.cmake)

# --- Engine library.
add_library(fathom_sim STATIC
  sim/csv_log.cc
  sim/frames.cc
  sim/install_paths.cc
  sim/model.cc
  sim/plugin_host.cc
  sim/plugin_loader.cc
  sim/rigid_body.cc
  sim/run_length.cc
  sim/simulation.cc
  sim/start_overlap.cc
  sim/urdf_dom.cc
  sim/energy_ledger.cc
  sim/vehicle_model.cc
  sim/world_loader.cc)
fathom_layer(fathom_sim sim PUBLIC)  # "sim/..." for fathom_sim and what links it
target_link_libraries(fathom_sim
  PUBLIC fathom_sdk Eigen3::Eigen PkgConfig::BULLET
  PRIVATE PkgConfig::URDFDOM PkgConfig::TINYXML2 assimp::assimp ${CMAKE_DL_LIBS})
# Where this fathom's plugins and models are (sim/install_paths.h): the build
# and source trees for a build-tree binary, its own prefix for an installed one.
target_compile_definitions(fathom_sim PRIVATE
  FATHOM_BUILD_DIR="${CMAKE_BINARY_DIR}"
  FATHOM_BUILD_PLUGIN_DIR="${FATHOM_PLUGIN_OUTPUT_DIR}"
  FATHOM_SOURCE_MODEL_DIR="${CMAKE_SOURCE_DIR}/models"
  FATHOM_INSTALL_PREFIX="${CMAKE_INSTALL_PREFIX}"
  FATHOM_INSTALL_PLUGIN_RELDIR="${FATHOM_INSTALL_PLUGIN_DIR}"
  FATHOM_INSTALL_MODEL_RELDIR="${CMAKE_INSTALL_DATADIR}/fathom/models")
target_compile_options(fathom_sim PRIVATE -Wall -Wextra)

# --- Built-in plugins: built and loaded exactly like third-party ones.
# Each plugins/<name>/<name>.cc is one plugin library. Every plugin is listed:
# a missing source file is a configure error, never a silently absent plugin.
# A plugin sees the SDK (include/) and its own layer, nothing of sim/ or of
# the other layers.
set(FATHOM_PLUGINS "")
foreach(p IN ITEMS scripted_wrench hydrodynamics restoring current disturbance thrusters state_sensor metrics)
  fathom_add_plugin(${p} plugins/${p}/${p}.cc)
  fathom_layer(${p} plugins PRIVATE)
  # Built-in plugins read the URDF's <gazebo> blocks with tinyxml2 (<fathom/marine/gazebo_block.h>).
  target_link_libraries(${p} PRIVATE PkgConfig::TINYXML2)
  list(APPEND FATHOM_PLUGINS ${p})
endforeach()
# Control stack: controllers/<name>/<name>.cc (inner loops, guidance, allocation).
foreach(p IN ITEMS pid smc_simple smc_improved references static_allocation qp_allocation los aguiar romulo)
  fathom_add_plugin(${p} controllers/${p}/${p}.cc)
  fathom_layer(${p} controllers PRIVATE)
  list(APPEND FATHOM_PLUGINS ${p})
endforeach()

# --- The CLI.
add_executable(fathom
  app/args.cc
  app/bench_command.cc
  app/identify_command.cc
  app/main.cc
  app/plot_command.cc
  app/plugins_command.cc
  app/render_command.cc
  app/run_command.cc
  app/run_common.cc
  app/sweep_command.cc
  app/run_directory.cc
  app/run_guard.cc
  app/vehicle_command.cc)
fathom_layer(fathom app PRIVATE)  # "app/..."; sim, render, sysid come with the libraries it links
target_link_libraries(fathom PRIVATE fathom_sim nlohmann_json::nlohmann_json)
target_compile_definitions(fathom PRIVATE FATHOM_VERSION="${PROJECT_VERSION}")
target_compile_options(fathom PRIVATE -Wall -Wextra)
add_dependencies(fathom ${FATHOM_PLUGINS})

# --- Install: CLI, plugins, SDK headers and the CMake package.
include(CMakePackageConfigHelpers)
install(TARGETS fathom RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${FATHOM_PLUGINS} LIBRARY DESTINATION ${FATHOM_INSTALL_PLUGIN_DIR})
install(DIRECTORY include/fathom DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The models and worlds, so that an installed fathom runs the README's worlds
# (share/fathom/worlds/... finds ../models/... as in the source tree) and
# resolves model="bluerov2_heavy" by name (sim/install_paths.h).
install(DIRECTORY models worlds DESTINATION ${CMAKE_INSTALL_DATADIR}/fathom)
install(TARGETS fathom_sdk EXPORT fathomTargets)
install(EXPORT fathomTargets NAMESPACE fathom:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fathom)
configure_package_config_file(cmake/fathomConfig.cmake.in "${CMAKE_BINARY_DIR}/fathomConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fathom
  PATH_VARS FATHOM_INSTALL_PLUGIN_DIR)
write_basic_package_version_file("${CMAKE_BINARY_DIR}/fathomConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_BINARY_DIR}/fathomConfig.cmake" "${CMAKE_BINARY_DIR}/fathomConfigVersion.cmake"
  cmake/FathomPlugin.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fathom)

if(FATHOM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# Headless rendering: the fathom_render library (the fathom CLI links it), its tests.
add_subdirectory(render)
# System identification: the fathom_sysid library (`fathom identify`), its tests.
add_subdirectory(sysid)
# Sweeps: the fathom_sweep library (`fathom sweep`), its tests.
add_subdirectory(sweep)
if(FATHOM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FATHOM_FUZZ)
  add_subdirectory(fuzz)
endif()
# The Python module `fathom` (pybind11; skipped, with a message, without
# pybind11-dev / python3-dev): docs/python.md. Not in a sanitizer build.
if(NOT FATHOM_SANITIZE)
  add_subdirectory(python)
endif()

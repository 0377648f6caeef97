# System identification (docs/sysid.md): Ceres problems for added mass and
# damping from logs. Added by the top-level CMakeLists.txt after render/.
find_package(Ceres REQUIRED)
find_package(GSL REQUIRED)  # chi-square and Student t quantiles (sysid/error_model.cc)

add_library(fathom_sysid STATIC
  equation_error.cc
  error_model.cc
  identify.cc
  input_reconstruction.cc
  log_data.cc
  output_error.cc
  report.cc
  structure.cc
  thruster_wrench.cc
  urdf_writeback.cc)
fathom_layer(fathom_sysid sysid PUBLIC)  # "sysid/..."; "sim/..." comes with fathom_sim
target_link_libraries(fathom_sysid
  PUBLIC fathom_sim Eigen3::Eigen Ceres::ceres
  PRIVATE GSL::gsl PkgConfig::TINYXML2 nlohmann_json::nlohmann_json)
target_compile_options(fathom_sysid PRIVATE -Wall -Wextra)

# The CLI's `fathom identify` (app/identify_command.cc) and `fathom vehicle` need it.
target_link_libraries(fathom PRIVATE fathom_sysid)

if(FATHOM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  foreach(t savitzky_golay log_data structure urdf_writeback thruster_wrench identify_validation identify_foreign)
    fathom_test(test_sysid_${t} ${CMAKE_SOURCE_DIR}/tests/sysid/test_${t}.cc)
    target_link_libraries(test_sysid_${t} PRIVATE fathom_sysid)
    # Tests that make their logs by running worlds/sysid/ with the CLI.
    add_dependencies(test_sysid_${t} fathom)
    target_compile_definitions(test_sysid_${t} PRIVATE FATHOM_EXE="$<TARGET_FILE:fathom>")
  endforeach()
endif()

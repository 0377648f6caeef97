# Headless rendering (docs/rendering.md): OSMesa (software OpenGL, llvmpipe),
# libpng, stb_truetype. Added by the top-level CMakeLists.txt after tests/.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_path(STB_INCLUDE_DIR stb/stb_truetype.h REQUIRED)  # Debian: libstb-dev
find_path(GLCOREARB_INCLUDE_DIR GL/glcorearb.h REQUIRED)  # Debian: libgl-dev

add_library(fathom_render STATIC
  camera.cc
  frame_writer.cc
  gl_context.cc
  gl_program.cc
  mission_renderer.cc
  plot.cc
  png_io.cc
  run_plots.cc
  scene.cc
  text_overlay.cc
  vehicle_mesh.cc)
fathom_layer(fathom_render render PUBLIC)  # "render/..."; "sim/..." comes with fathom_sim
target_include_directories(fathom_render PRIVATE ${STB_INCLUDE_DIR} ${GLCOREARB_INCLUDE_DIR})
target_link_libraries(fathom_render
  PUBLIC fathom_sim Eigen3::Eigen
  PRIVATE PkgConfig::OSMESA PNG::PNG ZLIB::ZLIB Threads::Threads)
target_compile_options(fathom_render PRIVATE -Wall -Wextra)

# The CLI's `fathom render` (app/render_command.cc) needs the library.
target_link_libraries(fathom PRIVATE fathom_render)

if(FATHOM_BUILD_TESTS)
  # fathom_test() comes from tests/CMakeLists.txt; GTest's imported targets are per directory.
  find_package(GTest REQUIRED)
  include(GoogleTest)
  foreach(t camera render_scene render_world render_cli plot)
    fathom_test(test_${t} ${CMAKE_SOURCE_DIR}/tests/render/test_${t}.cc)
    target_link_libraries(test_${t} PRIVATE fathom_render)
  endforeach()
  # test_render_cli runs the fathom binary.
  add_dependencies(test_render_cli fathom)
  target_compile_definitions(test_render_cli PRIVATE FATHOM_EXE="$<TARGET_FILE:fathom>")
  target_link_libraries(test_render_scene PRIVATE assimp::assimp)  # writes meshes in each format
endif()

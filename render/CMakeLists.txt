# Headless rendering (docs/rendering.md): OSMesa (software OpenGL, llvmpipe),
# libpng, stb_truetype. Added by the top-level CMakeLists.txt after tests/.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# libOSMesa is not linked: render/gl_context.cc dlopens it by its soname when
# the first frame is drawn, so that a fathom process that draws nothing never
# loads it and libLLVM behind it (~60 ms of relocations at every start).
# tests/render/lazy_osmesa_test.sh checks that nothing fathom builds needs it.
find_library(FATHOM_OSMESA_LIBRARY NAMES OSMesa HINTS ${OSMESA_LIBRARY_DIRS} ${OSMESA_LIBDIR} REQUIRED)
if(NOT CMAKE_READELF)
  message(FATAL_ERROR "readelf (binutils) is needed to read the soname of ${FATHOM_OSMESA_LIBRARY}")
endif()
execute_process(COMMAND ${CMAKE_READELF} -d "${FATHOM_OSMESA_LIBRARY}" OUTPUT_VARIABLE FATHOM_OSMESA_DYNAMIC
                RESULT_VARIABLE FATHOM_OSMESA_READELF ERROR_QUIET)
if(NOT FATHOM_OSMESA_READELF EQUAL 0 OR NOT FATHOM_OSMESA_DYNAMIC MATCHES "Library soname: \\[([^]]+)\\]")
  message(FATAL_ERROR "cannot read the soname of ${FATHOM_OSMESA_LIBRARY} with ${CMAKE_READELF} -d")
endif()
set(FATHOM_OSMESA_SONAME "${CMAKE_MATCH_1}")
message(STATUS "OSMesa: ${FATHOM_OSMESA_LIBRARY}, loaded at the first frame as ${FATHOM_OSMESA_SONAME}")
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
target_include_directories(fathom_render PRIVATE ${STB_INCLUDE_DIR} ${GLCOREARB_INCLUDE_DIR} ${OSMESA_INCLUDE_DIRS})
target_compile_definitions(fathom_render PRIVATE FATHOM_OSMESA_SONAME="${FATHOM_OSMESA_SONAME}")
target_link_libraries(fathom_render
  PUBLIC fathom_sim Eigen3::Eigen
  PRIVATE PNG::PNG ZLIB::ZLIB Threads::Threads ${CMAKE_DL_LIBS})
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
  # libOSMesa is loaded only when a frame is drawn, and a broken one is a clear error.
  add_test(NAME render_lazy_osmesa
           COMMAND env FATHOM_EXE=$<TARGET_FILE:fathom> FATHOM_BUILD=${CMAKE_BINARY_DIR} SRC=${CMAKE_SOURCE_DIR}
                   OSMESA_SONAME=${FATHOM_OSMESA_SONAME} bash ${CMAKE_SOURCE_DIR}/tests/render/lazy_osmesa_test.sh)
endif()

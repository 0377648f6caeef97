# The Python module `fathom` (docs/python.md): the _fathom extension (pybind11,
# against fathom_sim) and the fathom/ package around it. Both land in
# ${CMAKE_BINARY_DIR}/python/fathom/, so `PYTHONPATH=build/python` imports the
# build tree's module; `cmake --install` puts the package where Debian's
# /usr/bin/python3 looks (<prefix>/lib/python3/dist-packages for /usr,
# <prefix>/lib/python3.X/dist-packages otherwise, e.g. /usr/local).
# Needs Debian's pybind11-dev, python3-dev and python3-numpy (scripts/setup.sh);
# without them the rest of fathom builds and this folder is skipped.
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for (Debian's)")
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
if(NOT Python_FOUND)
  message(STATUS "python3-dev not found: the Python module is not built (apt-get install python3-dev pybind11-dev python3-numpy)")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found: the Python module is not built (apt-get install pybind11-dev)")
  return()
endif()
execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy" RESULT_VARIABLE FATHOM_NUMPY_MISSING OUTPUT_QUIET ERROR_QUIET)
if(FATHOM_NUMPY_MISSING)
  message(STATUS "numpy not importable by ${Python_EXECUTABLE}: the Python module is built but its tests are skipped (apt-get install python3-numpy)")
endif()

set(FATHOM_PY_DIR "${CMAKE_BINARY_DIR}/python/fathom")
# The vector environment's C++ core (no Python): the module and bench/bench_vector_env link it.
add_library(fathom_vector_env STATIC src/vector_env.cc)
fathom_layer(fathom_vector_env python PUBLIC)
target_link_libraries(fathom_vector_env PUBLIC fathom_sim Threads::Threads)
target_compile_options(fathom_vector_env PRIVATE -Wall -Wextra)
pybind11_add_module(_fathom src/module.cc)
target_link_libraries(_fathom PRIVATE fathom_vector_env)
target_compile_options(_fathom PRIVATE -Wall -Wextra)
set_target_properties(_fathom PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${FATHOM_PY_DIR}")
add_dependencies(_fathom ${FATHOM_PLUGINS})

# The `python` controller plugin (<plugin file="python" module=... class=...>):
# fathom_python.so, not linked to libpython, and its CPython half in
# plugins/python/fathom_python_impl.so (python/plugin/python_plugin.cc says why).
fathom_add_plugin(python_plugin plugin/python_plugin.cc)
set_target_properties(python_plugin PROPERTIES OUTPUT_NAME fathom_python)
target_link_libraries(python_plugin PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(python_plugin PRIVATE
  FATHOM_LIBPYTHON="libpython${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}.so.1.0")
add_library(fathom_python_impl MODULE plugin/python_impl.cc)
target_include_directories(fathom_python_impl PRIVATE ${Python_INCLUDE_DIRS})
set_target_properties(fathom_python_impl PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                      LIBRARY_OUTPUT_DIRECTORY "${FATHOM_PLUGIN_OUTPUT_DIR}/python")
add_dependencies(python_plugin fathom_python_impl)
install(TARGETS python_plugin LIBRARY DESTINATION ${FATHOM_INSTALL_PLUGIN_DIR})
install(TARGETS fathom_python_impl LIBRARY DESTINATION ${FATHOM_INSTALL_PLUGIN_DIR}/python)

# The pure-Python part, copied next to the extension at build time.
file(GLOB FATHOM_PY_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fathom/*.py")
set(FATHOM_PY_COPIES "")
foreach(src IN LISTS FATHOM_PY_SOURCES)
  get_filename_component(name "${src}" NAME)
  add_custom_command(OUTPUT "${FATHOM_PY_DIR}/${name}" COMMAND ${CMAKE_COMMAND} -E copy_if_different "${src}" "${FATHOM_PY_DIR}/${name}"
                     DEPENDS "${src}" VERBATIM)
  list(APPEND FATHOM_PY_COPIES "${FATHOM_PY_DIR}/${name}")
endforeach()
add_custom_target(fathom_python ALL DEPENDS ${FATHOM_PY_COPIES} _fathom python_plugin)

if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(FATHOM_PY_INSTALL_DIR "lib/python3/dist-packages")
else()
  set(FATHOM_PY_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages")
endif()
install(TARGETS _fathom LIBRARY DESTINATION "${FATHOM_PY_INSTALL_DIR}/fathom")
install(FILES ${FATHOM_PY_SOURCES} DESTINATION "${FATHOM_PY_INSTALL_DIR}/fathom")
# The tasks' worlds and the vehicle they use (fathom.tasks finds <prefix>/share/fathom).
install(DIRECTORY "${CMAKE_SOURCE_DIR}/worlds/python" DESTINATION "${CMAKE_INSTALL_DATADIR}/fathom/worlds"
        PATTERN "heading_python.world" EXCLUDE)  # needs examples/ (source tree only)
install(DIRECTORY "${CMAKE_SOURCE_DIR}/models/bluerov2_heavy" DESTINATION "${CMAKE_INSTALL_DATADIR}/fathom/models")

if(FATHOM_BUILD_TESTS AND NOT FATHOM_NUMPY_MISSING)
  # pytest (Debian's python3-pytest) when importable, else the standard library's unittest.
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest" RESULT_VARIABLE FATHOM_PYTEST_MISSING OUTPUT_QUIET ERROR_QUIET)
  if(FATHOM_PYTEST_MISSING)
    set(FATHOM_PY_TEST_CMD -m unittest discover -s "${CMAKE_CURRENT_SOURCE_DIR}/tests" -t "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  else()
    set(FATHOM_PY_TEST_CMD -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  endif()
  add_test(NAME python_module COMMAND ${Python_EXECUTABLE} ${FATHOM_PY_TEST_CMD} WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}")
  set_tests_properties(python_module PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FATHOM_SOURCE_DIR=${CMAKE_SOURCE_DIR};FATHOM_EXE=$<TARGET_FILE:fathom>"
                       TIMEOUT 600)
endif()

# bench/bench_vector_env.cc: the vector environment's C++ core without Python
# (built here, with the target it measures; Google Benchmark as in bench/).
if(FATHOM_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(bench_vector_env "${CMAKE_SOURCE_DIR}/bench/bench_vector_env.cc")
    target_link_libraries(bench_vector_env PRIVATE fathom_vector_env benchmark::benchmark)
    target_compile_definitions(bench_vector_env PRIVATE FATHOM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    add_dependencies(bench_vector_env ${FATHOM_PLUGINS})
  endif()
endif()

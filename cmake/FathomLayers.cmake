# The layers of the source tree as include roots, so that the build refuses a
# reach-in: `#include "sim/bus.h"` resolves only for a target that links the
# layer exposing it.
#
#   SDK  include/fathom (math, marine, ABI)  <  sim  <  {plugins, controllers}
#                                                sim  <  render, sysid  <  app
#
# The repository root is never an include path of a layer's target. Instead,
# each layer folder L gets its own include root in the build tree,
# ${CMAKE_BINARY_DIR}/layers/L/, holding a single symlink L -> ${CMAKE_SOURCE_DIR}/L:
# with that root on a target's path "L/..." resolves, and no other folder of
# the tree does. fathom_layer(TARGET L [PUBLIC|PRIVATE|INTERFACE]) puts the
# root on TARGET's path (PRIVATE by default); PUBLIC passes it on to what
# links TARGET, the way fathom_sim exposes sim/ to render, sysid and app.
#
# What that leaves: a quoted include is also looked up next to the including
# file, so `#include "../other_layer/x.h"` still compiles; the layering test
# (tests/layering_test.py) refuses those, and everything else the layer order
# forbids, file by file.
function(fathom_layer target layer)
  set(scope PRIVATE)
  if(ARGC GREATER 2)
    set(scope "${ARGV2}")
  endif()
  if(NOT IS_DIRECTORY "${CMAKE_SOURCE_DIR}/${layer}")
    message(FATAL_ERROR "fathom_layer(${target} ${layer}): no folder ${CMAKE_SOURCE_DIR}/${layer}")
  endif()
  set(root "${CMAKE_BINARY_DIR}/layers/${layer}")
  if(NOT IS_SYMLINK "${root}/${layer}")
    file(MAKE_DIRECTORY "${root}")
    file(CREATE_LINK "${CMAKE_SOURCE_DIR}/${layer}" "${root}/${layer}" SYMBOLIC)
  endif()
  target_include_directories(${target} ${scope} "${root}")
endfunction()

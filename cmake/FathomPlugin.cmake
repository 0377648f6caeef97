# fathom_add_plugin(NAME SOURCES...)
# Builds a fathom plugin as a loadable module named fathom_<NAME>.so, the file
# name `<plugin file="NAME">` looks for on the search path. Used both inside the
# fathom tree and by out-of-tree plugins after find_package(fathom).
function(fathom_add_plugin name)
  if(TARGET fathom::sdk)
    set(_fathom_sdk fathom::sdk)
  else()
    set(_fathom_sdk fathom_sdk)
  endif()
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE ${_fathom_sdk})
  set_target_properties(${name} PROPERTIES
    PREFIX ""
    OUTPUT_NAME "fathom_${name}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_compile_features(${name} PRIVATE cxx_std_17)
endfunction()

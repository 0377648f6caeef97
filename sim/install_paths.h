// Where this fathom's own files are: its plugins and its models. A fathom run
// from its build tree uses the build tree's plugins and the source tree's
// models; an installed one (any copy of an install prefix, wherever it was
// moved) uses only its own prefix, and never looks into a build or source tree.
//
// "This fathom" is the executable or shared library that holds this code
// (dladdr): build/bin/fathom, a test binary, the Python module, or
// PREFIX/bin/fathom. It counts as a build-tree binary when it lies inside the
// build directory CMake configured (FATHOM_BUILD_DIR, compared as text, so an
// installed fathom does not even stat the build tree).
//
// Plugin folders (after $FATHOM_PLUGIN_PATH, which PluginLoader puts first):
//   build tree:  <build>/plugins
//   installed:   <this binary>/../<libdir>/fathom/plugins (its own prefix),
//                then <CMAKE_INSTALL_PREFIX>/<libdir>/fathom/plugins
// Model folders (after $FATHOM_MODEL_PATH, colon-separated), in which a
// model="NAME" of a world file is NAME/NAME.urdf, NAME/model.urdf or NAME.urdf:
//   build tree:  <source>/models
//   installed:   <this binary>/../share/fathom/models, then
//                <CMAKE_INSTALL_PREFIX>/share/fathom/models
// Folders that do not exist are left out.
#ifndef FATHOM_SIM_INSTALL_PATHS_H_
#define FATHOM_SIM_INSTALL_PATHS_H_

#include <string>
#include <vector>

namespace fathom {

// True when this fathom runs from the build tree it was built in.
bool RunningFromBuildTree();
// fathom's own plugin folders, as above (without $FATHOM_PLUGIN_PATH).
std::vector<std::string> OwnPluginDirs();
// $FATHOM_MODEL_PATH's folders, then fathom's own model folders.
std::vector<std::string> ModelSearchPath();
// The URDF of model NAME on ModelSearchPath(), "" if none; `looked` (if not
// null) gets the folders searched, one per line, for the error message.
std::string FindModelByName(const std::string& name, std::string* looked = nullptr);
// A colon-separated environment variable's non-empty entries.
std::vector<std::string> PathListFromEnv(const char* variable);

}  // namespace fathom

#endif  // FATHOM_SIM_INSTALL_PATHS_H_

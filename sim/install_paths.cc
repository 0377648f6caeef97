#include "sim/install_paths.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

#ifndef FATHOM_BUILD_DIR
#define FATHOM_BUILD_DIR ""
#endif
#ifndef FATHOM_BUILD_PLUGIN_DIR
#define FATHOM_BUILD_PLUGIN_DIR ""
#endif
#ifndef FATHOM_SOURCE_MODEL_DIR
#define FATHOM_SOURCE_MODEL_DIR ""
#endif
#ifndef FATHOM_INSTALL_PREFIX
#define FATHOM_INSTALL_PREFIX ""
#endif
#ifndef FATHOM_INSTALL_PLUGIN_RELDIR
#define FATHOM_INSTALL_PLUGIN_RELDIR "lib/fathom/plugins"
#endif
#ifndef FATHOM_INSTALL_MODEL_RELDIR
#define FATHOM_INSTALL_MODEL_RELDIR "share/fathom/models"
#endif

namespace fathom {
namespace {

namespace fs = std::filesystem;

// The file of the executable or shared object this function is linked into.
fs::path SelfFile() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&SelfFile), &info) == 0 || !info.dli_fname || !*info.dli_fname) return {};
  std::error_code ec;
  fs::path p = fs::canonical(info.dli_fname, ec);
  if (ec) {
    // dli_fname of the main program can be argv[0]; /proc/self/exe is exact.
    p = fs::canonical("/proc/self/exe", ec);
    if (ec) return {};
  }
  return p;
}

bool IsDir(const fs::path& p) {
  std::error_code ec;
  return !p.empty() && fs::is_directory(p, ec);
}

// The installed binary's prefix: <prefix>/bin/fathom -> <prefix>.
fs::path OwnPrefix() {
  const fs::path self = SelfFile();
  return self.empty() ? fs::path() : self.parent_path().parent_path();
}

void AddIfDir(std::vector<std::string>* out, const fs::path& p) {
  if (IsDir(p)) out->push_back(p.lexically_normal().string());
}

}  // namespace

bool RunningFromBuildTree() {
  static const bool in_build = [] {
    const std::string build = FATHOM_BUILD_DIR;
    if (build.empty()) return false;
    const std::string self = SelfFile().string();
    const std::string root = build.back() == '/' ? build : build + "/";
    return self.compare(0, root.size(), root) == 0;
  }();
  return in_build;
}

std::vector<std::string> PathListFromEnv(const char* variable) {
  std::vector<std::string> out;
  const char* env = std::getenv(variable);
  if (!env) return out;
  const std::string s(env);
  size_t start = 0;
  while (start <= s.size()) {
    const size_t colon = s.find(':', start);
    const std::string part = s.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    if (!part.empty()) out.push_back(part);
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return out;
}

namespace {
// fathom's own folder of one kind: the build or source tree's for a build-tree
// binary, else <own prefix>/<reldir>, then <configured prefix>/<reldir>.
void AddOwnDirs(std::vector<std::string>* out, const char* tree_dir, const char* reldir) {
  if (RunningFromBuildTree()) {
    AddIfDir(out, tree_dir);
    return;
  }
  const fs::path prefix = OwnPrefix();
  if (!prefix.empty()) AddIfDir(out, prefix / reldir);
  if (*FATHOM_INSTALL_PREFIX) AddIfDir(out, fs::path(FATHOM_INSTALL_PREFIX) / reldir);
}
}  // namespace

std::vector<std::string> OwnPluginDirs() {
  std::vector<std::string> out;
  AddOwnDirs(&out, FATHOM_BUILD_PLUGIN_DIR, FATHOM_INSTALL_PLUGIN_RELDIR);
  return out;
}

std::vector<std::string> ModelSearchPath() {
  std::vector<std::string> out = PathListFromEnv("FATHOM_MODEL_PATH");
  AddOwnDirs(&out, FATHOM_SOURCE_MODEL_DIR, FATHOM_INSTALL_MODEL_RELDIR);
  return out;
}

std::string FindModelByName(const std::string& name, std::string* looked) {
  std::error_code ec;
  for (const std::string& dir : ModelSearchPath()) {
    for (const fs::path& p : {fs::path(dir) / name / (name + ".urdf"), fs::path(dir) / name / "model.urdf",
                              fs::path(dir) / (name + ".urdf")})
      if (fs::is_regular_file(p, ec)) return p.lexically_normal().string();
    if (looked) *looked += "\n  " + dir;
  }
  return "";
}

}  // namespace fathom

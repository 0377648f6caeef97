#include "sim/plugin_loader.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <filesystem>
#include <set>

#include <fathom/input_file.h>

#include "sim/error.h"
#include "sim/install_paths.h"


namespace fathom {
namespace fs = std::filesystem;

const char* KindName(int kind) {
  switch (kind) {
    case FATHOM_KIND_SENSOR: return "sensor";
    case FATHOM_KIND_GUIDANCE: return "guidance";
    case FATHOM_KIND_CONTROLLER: return "controller";
    case FATHOM_KIND_ALLOCATOR: return "allocator";
    case FATHOM_KIND_ACTUATOR: return "actuator";
    case FATHOM_KIND_ENVIRONMENT: return "environment";
    default: return "unknown";
  }
}

std::vector<std::string> PluginLoader::DefaultSearchPath() {
  // $FATHOM_PLUGIN_PATH, then this fathom's own folders: the build tree's for
  // a build-tree binary, its install prefix's for an installed one (sim/install_paths.h).
  std::vector<std::string> out = PathListFromEnv("FATHOM_PLUGIN_PATH");
  for (const std::string& d : OwnPluginDirs()) out.push_back(d);
  // Drop duplicates, keep order.
  std::vector<std::string> unique;
  std::set<std::string> seen;
  for (const std::string& d : out) {
    std::error_code ec;
    const std::string key = fs::weakly_canonical(d, ec).string();
    if (seen.insert(key).second) unique.push_back(d);
  }
  return unique;
}

PluginLoader::PluginLoader(std::vector<std::string> search_path) : search_path_(std::move(search_path)) {}

PluginLibrary::~PluginLibrary() {
  if (handle) dlclose(handle);
}

PluginLoader::~PluginLoader() = default;

std::string PluginLoader::Resolve(const std::string& file, const std::string& base_dir) const {
  const bool is_path = file.find('/') != std::string::npos || fs::path(file).extension() == ".so";
  if (is_path) {
    fs::path p(file);
    if (p.is_relative()) p = fs::path(base_dir) / p;
    // dlopen opens it itself: only a regular file reaches it (a FIFO would block).
    constexpr InputFileKind kPluginLibrary{"plugin library", 1024 * kMiB};
    const std::string problem = CheckInputFile(p.lexically_normal().string(), kPluginLibrary);
    if (!problem.empty()) throw InputError("plugin library " + p.lexically_normal().string() + ": " + problem);
    return p.lexically_normal().string();
  }
  std::string looked;
  for (const std::string& dir : search_path_) {
    for (const std::string& name : {"fathom_" + file + ".so", file + ".so", "lib" + file + ".so"}) {
      const fs::path p = fs::path(dir) / name;
      std::error_code ec;
      if (fs::is_regular_file(p, ec)) return p.string();
    }
    looked += "\n  " + dir;
  }
  throw InputError("no plugin '" + file + "' on the search path (set FATHOM_PLUGIN_PATH to add folders); looked in:" +
                   (looked.empty() ? std::string("\n  (no folders)") : looked));
}

std::shared_ptr<const PluginLibrary> PluginLoader::Load(const std::string& path) {
  auto it = cache_.find(path);
  if (it != cache_.end()) return it->second;
  auto lib = std::make_shared<PluginLibrary>();
  lib->path = path;
  lib->handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib->handle) throw InputError(path + ": cannot load plugin library: " + std::string(dlerror()));
  dlerror();
  void* sym = dlsym(lib->handle, FATHOM_PLUGIN_ENTRY_SYMBOL);
  if (!sym) {
    throw InputError(path + ": not a fathom plugin: it does not export '" FATHOM_PLUGIN_ENTRY_SYMBOL "'");
  }
  const fathom_plugin_desc* d = reinterpret_cast<fathom_plugin_entry_fn>(sym)();
  std::string problem;
  if (!d) {
    problem = "its entry returned no descriptor";
  } else if (d->abi_version == 1u) {
    problem = "it was built for plugin ABI version 1, this fathom speaks version " +
              std::to_string(FATHOM_ABI_VERSION) +
              ": version 2 moves every plugin's running state to the host. Rebuild it against this fathom's SDK; a "
              "C++ plugin adds `template <class S> void State(S& s) { s(member, ...); }` listing what its Step "
              "changes (an empty one if nothing), and Reset() becomes Reset(uint64_t seed) (often not needed any "
              "more); a C plugin implements reset(self, seed), state_size, save_state and load_state "
              "(<fathom/plugin.h>, docs/plugin-guide.md)";
  } else if (d->abi_version == 2u) {
    problem = "it was built for plugin ABI version 2, this fathom speaks version " +
              std::to_string(FATHOM_ABI_VERSION) +
              ": version 3 adds the stage evaluation environment plugins give the 4th-order integrator "
              "(`evaluate`, optional). Rebuild it against this fathom's SDK: a C++ plugin needs no source change "
              "(an environment plugin may add `void Evaluate(const fathom::StageInfo&) const`); a C plugin sets "
              "`evaluate` to NULL or implements it (<fathom/plugin.h>, docs/plugin-guide.md)";
  } else if (d->abi_version != FATHOM_ABI_VERSION) {
    problem = "it was built for plugin ABI version " + std::to_string(d->abi_version) + ", this fathom speaks version " +
              std::to_string(FATHOM_ABI_VERSION) + ": rebuild it against this fathom's SDK";
  } else if (d->struct_size != sizeof(fathom_plugin_desc)) {
    problem = "its descriptor is " + std::to_string(d->struct_size) + " bytes, this fathom expects " +
              std::to_string(sizeof(fathom_plugin_desc)) + " (a stale or mismatched SDK header): rebuild it";
  } else if (!d->name || !*d->name || !d->version || !d->create || !d->configure || !d->step || !d->destroy ||
             !d->reset || !d->state_size || !d->save_state || !d->load_state ||
             (d->num_params > 0 && !d->params) || d->num_params < 0) {
    problem = "its descriptor is incomplete (name, version, create, configure, reset, step, state_size, "
              "save_state, load_state and destroy are required)";
  } else if (d->kind < FATHOM_KIND_SENSOR || d->kind > FATHOM_KIND_ENVIRONMENT) {
    problem = "it declares an unknown kind " + std::to_string(d->kind);
  } else if (d->evaluate && d->kind != FATHOM_KIND_ENVIRONMENT && d->kind != FATHOM_KIND_ACTUATOR) {
    problem = "it has a stage evaluation (`evaluate`) but is neither an actuator nor an environment plugin: only "
              "the forces on the body are evaluated at the integrator's intermediate states";
  }
  if (!problem.empty()) throw InputError(path + ": plugin refused: " + problem);
  lib->desc = d;
  cache_.emplace(path, lib);
  return lib;
}

std::vector<std::string> PluginLoader::Discover() const {
  std::vector<std::string> out;
  std::set<std::string> names;
  for (const std::string& dir : search_path_) {
    std::error_code ec;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.is_regular_file(ec) && e.path().extension() == ".so") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& p : files)
      if (names.insert(p.filename().string()).second) out.push_back(p.string());
  }
  return out;
}

}  // namespace fathom

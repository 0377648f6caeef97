// Finds plugin libraries on the search path, dlopens them and checks their
// descriptor: an ABI version or struct size mismatch, a missing entry symbol
// or a malformed descriptor is refused with a message naming the file.
#ifndef FATHOM_SIM_PLUGIN_LOADER_H_
#define FATHOM_SIM_PLUGIN_LOADER_H_

#include <fathom/plugin.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace fathom {

// A loaded library. Shared: a compiled Model holds its plugins' libraries, so
// a library stays loaded while any model (or clone of a run) uses it, even
// after the loader that opened it is gone.
struct PluginLibrary {
  PluginLibrary() = default;
  ~PluginLibrary();  // dlclose
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;
  std::string path;
  void* handle = nullptr;
  const fathom_plugin_desc* desc = nullptr;
};

class PluginLoader {
 public:
  // Search order: $FATHOM_PLUGIN_PATH (':'-separated), the build tree's plugin
  // folder, <exe>/../lib/fathom/plugins, the install prefix's plugin folder.
  static std::vector<std::string> DefaultSearchPath();

  explicit PluginLoader(std::vector<std::string> search_path = DefaultSearchPath());
  ~PluginLoader();
  PluginLoader(const PluginLoader&) = delete;
  PluginLoader& operator=(const PluginLoader&) = delete;

  // `file` is a plugin name ("scripted_wrench" -> fathom_scripted_wrench.so or
  // scripted_wrench.so in each folder) or a path to a .so (relative to base_dir).
  // Throws InputError listing where it looked.
  std::string Resolve(const std::string& file, const std::string& base_dir) const;
  // Cached per path. Throws InputError.
  std::shared_ptr<const PluginLibrary> Load(const std::string& path);
  // Every loadable-looking plugin file on the search path (first of each name).
  std::vector<std::string> Discover() const;
  const std::vector<std::string>& search_path() const { return search_path_; }

 private:
  std::vector<std::string> search_path_;
  std::map<std::string, std::shared_ptr<PluginLibrary>> cache_;
};

const char* KindName(int kind);

}  // namespace fathom

#endif  // FATHOM_SIM_PLUGIN_LOADER_H_

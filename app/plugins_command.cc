// fathom plugins [NAME] — every plugin on the search path with its kind,
// version and parameters (name, type, default, unit, help).
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/args.h"
#include "app/commands.h"
#include "app/exit_codes.h"
#include "sim/error.h"
#include "sim/plugin_loader.h"

namespace fathom {

int PluginsCommand(const std::vector<std::string>& argv) {
  const std::vector<OptionSpec> options = {{"help", false, false, "this help"}};
  const ParsedArgs a = ParseArgs(argv, options);
  if (a.Has("help")) {
    std::cout << "usage: fathom plugins [NAME]\n\nLists the plugins on the search path ($FATHOM_PLUGIN_PATH, then "
                 "fathom's own folder: the build tree's for a build-tree fathom, else its install prefix's).\n";
    return kExitOk;
  }
  if (a.positionals.size() > 1)
    throw InputError("fathom plugins: expected at most one NAME, got " + std::to_string(a.positionals.size()));
  if (!a.positionals.empty() && a.positionals[0].empty())
    throw InputError("fathom plugins: the NAME is empty: give a plugin name, or none to list them all");
  const std::string only = a.positionals.empty() ? "" : a.positionals[0];
  PluginLoader loader;
  std::cout << "search path:\n";
  for (const std::string& d : loader.search_path()) std::cout << "  " << d << "\n";
  int shown = 0;
  for (const std::string& path : loader.Discover()) {
    const fathom_plugin_desc* d = nullptr;
    try {
      d = loader.Load(path)->desc;
    } catch (const InputError& e) {
      std::cerr << "fathom: warning: skipping " << e.what() << "\n";
      continue;
    }
    if (!only.empty() && only != d->name) continue;
    ++shown;
    std::cout << "\n" << d->name << "  (" << KindName(d->kind) << ", version " << d->version << ")\n";
    if (d->summary && *d->summary) std::cout << "  " << d->summary << "\n";
    std::cout << "  file: " << path << "\n";
    if (d->kind == FATHOM_KIND_CONTROLLER)
      std::cout << "  default dofs: " << (d->default_dofs && *d->default_dofs ? d->default_dofs : "all") << "\n";
    if (d->num_params == 0) {
      std::cout << "  parameters: none\n";
      continue;
    }
    std::cout << "  parameters:\n";
    std::printf("    %-24s %-10s %-14s %-10s %s\n", "name", "type", "default", "unit", "help");
    std::fflush(stdout);
    for (int i = 0; i < d->num_params; ++i) {
      const fathom_param_info& p = d->params[i];
      std::string type = p.type ? p.type : "";
      if (type == "vector" && p.size > 0) type += "[" + std::to_string(p.size) + "]";
      const std::string def = p.default_value ? (*p.default_value ? p.default_value : "-") : "(required)";
      std::printf("    %-24s %-10s %-14s %-10s %s\n", p.name, type.c_str(), def.c_str(), p.unit ? p.unit : "",
                  p.help ? p.help : "");
    }
    std::fflush(stdout);
  }
  if (!only.empty() && shown == 0) throw InputError("no plugin named '" + only + "' on the search path");
  return kExitOk;
}

}  // namespace fathom

// What the fuzz targets share: the source tree's paths, one plugin loader per
// process (libraries stay loaded), and the rule for exceptions: the errors
// fathom reports to users (InputError, exit 2; PluginRuntimeError, exit 4;
// DivergedError, exit 3) are expected outcomes of bad input; any other
// exception escaping fathom's code is a bug and aborts, so libFuzzer keeps the
// input as a crash.
#ifndef FATHOM_FUZZ_FUZZ_COMMON_H_
#define FATHOM_FUZZ_FUZZ_COMMON_H_

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "sim/error.h"
#include "sim/plugin_loader.h"

#ifndef FATHOM_SOURCE_DIR
#error "FATHOM_SOURCE_DIR must be defined"
#endif

namespace fathom::fuzz {

inline std::string SourcePath(const std::string& rel) { return std::string(FATHOM_SOURCE_DIR) + "/" + rel; }

inline PluginLoader& Loader() {
  static PluginLoader* loader = new PluginLoader();  // never unloaded: plugins stay mapped
  return *loader;
}

template <class F>
void Guard(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const PluginRuntimeError&) {
  } catch (const DivergedError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: unexpected exception: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: unexpected non-standard exception\n");
    std::abort();
  }
}

}  // namespace fathom::fuzz

#endif  // FATHOM_FUZZ_FUZZ_COMMON_H_

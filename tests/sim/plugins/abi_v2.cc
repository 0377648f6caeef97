// Test plugin: a plugin built for ABI version 2 (before the stage evaluation).
// The loader must refuse it and say that a rebuild is enough.
#include <stdint.h>

#include <fathom/plugin.h>

namespace {
// The leading fields of a version-2 descriptor: all the loader reads of it.
struct DescV2 {
  uint32_t abi_version;
  uint32_t struct_size;
  const char* name;
  const char* version;
};
const DescV2 g_desc = {2u, 152u, "abi_v2", "0.1.0"};
}  // namespace

extern "C" FATHOM_EXPORT const fathom_plugin_desc* fathom_plugin_entry(void) {
  return reinterpret_cast<const fathom_plugin_desc*>(&g_desc);
}

// Test plugin: a plugin built for ABI version 1 (before the host owned the
// running state). The loader must refuse it and say what to change.
#include <stdint.h>

#include <fathom/plugin.h>

namespace {
// The leading fields of a version-1 descriptor: all the loader reads of it.
struct DescV1 {
  uint32_t abi_version;
  uint32_t struct_size;
  const char* name;
  const char* version;
};
const DescV1 g_desc = {1u, 120u, "abi_v1", "0.1.0"};
}  // namespace

extern "C" FATHOM_EXPORT const fathom_plugin_desc* fathom_plugin_entry(void) {
  return reinterpret_cast<const fathom_plugin_desc*>(&g_desc);
}

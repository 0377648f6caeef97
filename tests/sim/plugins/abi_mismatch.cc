// Test plugin: claims a future ABI version; the loader must refuse it.
#include <fathom/plugin.h>

static fathom_plugin_desc g_desc = {42u, sizeof(fathom_plugin_desc), "abi_mismatch", "9.9",
                                    FATHOM_KIND_ENVIRONMENT, "wrong ABI", "", nullptr, 0, nullptr, nullptr,
                                    nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
extern "C" FATHOM_EXPORT const fathom_plugin_desc* fathom_plugin_entry(void) { return &g_desc; }

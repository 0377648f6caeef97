// Test plugin: right ABI version but a descriptor of another size (a stale header).
#include <fathom/plugin.h>

static fathom_plugin_desc g_desc = {FATHOM_ABI_VERSION, sizeof(fathom_plugin_desc) - 8, "size_mismatch", "1.0",
                                    FATHOM_KIND_ENVIRONMENT, "wrong size", "", nullptr, 0, nullptr, nullptr,
                                    nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
extern "C" FATHOM_EXPORT const fathom_plugin_desc* fathom_plugin_entry(void) { return &g_desc; }

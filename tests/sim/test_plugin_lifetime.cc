// A plugin library's descriptor lives exactly as long as the library: loading
// and unloading the same world many times in one process (a Python session, a
// sweep worker) keeps memory flat. Before, every load leaked the descriptor,
// its parameter table and strings (include/fathom/detail/plugin_adapter.h,
// DescStorage), because the loader dlcloses the library when the last model
// using it goes.
#include <dlfcn.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "sim/plugin_loader.h"
#include "sim/simulation.h"
#include "sim/world_loader.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

// Resident set size, bytes (/proc/self/statm, field 2).
double ResidentBytes() {
  std::ifstream in("/proc/self/statm");
  long size = 0, resident = 0;
  in >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

TEST(PluginLifetime, LoadingTheSameWorldAThousandTimesKeepsMemoryFlat) {
#if defined(__SANITIZE_ADDRESS__)
  // ASan owns the allocator (freed memory waits in its quarantine) and maps
  // shadow memory for each dlopen: the resident set grows ~1 MB per load
  // without a leak. What this test guards, the descriptor freed with its
  // library, is checked there by LeakSanitizer at exit instead.
  GTEST_SKIP() << "resident-set growth is not measurable under AddressSanitizer";
#endif
  // Plugins with long parameter tables (scripted_wrench, thrusters, the QP
  // allocator) leaked the most.
  const WorldSpec spec = LoadWorldFile(testing::SourceDir() + "/worlds/bluerov_closed_loop.world", {});
  const auto load_once = [&] {
    PluginLoader loader(testing::TestSearchPath());
    Simulation sim(spec, &loader);
    ASSERT_GT(sim.num_vehicles(), 0);
  };
  // The library really goes away with the last model (else nothing is tested).
  const std::string lib = std::string(FATHOM_PLUGIN_DIR) + "/fathom_qp_allocation.so";
  load_once();
  EXPECT_EQ(dlopen(lib.c_str(), RTLD_NOW | RTLD_NOLOAD), nullptr) << lib << " is still loaded after its model went";

  for (int i = 0; i < 100; ++i) load_once();  // allocator pools and caches settle
  const double before = ResidentBytes();
  for (int i = 0; i < 1000; ++i) load_once();
  const double growth = ResidentBytes() - before;
  std::printf("resident set: %.1f MB after 100 loads, %+.1f kB after 1000 more (%.0f bytes per load)\n",
              before / 1e6, growth / 1e3, growth / 1000);
  // The leak was several kB per load (MBs here); 1 kB per load is noise.
  EXPECT_LT(growth, 1000.0 * 1000);
}

}  // namespace
}  // namespace fathom

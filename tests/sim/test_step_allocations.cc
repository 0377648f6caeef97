// A physics step allocates no memory (issue 18): this test binary replaces the
// global operator new and delete, and malloc, calloc and realloc (Eigen's
// dynamic matrices and C plugins allocate with malloc), by counting versions;
// the plugins, loaded with dlopen, bind to them as every library of the
// process does. After a warm-up (every plugin has run, every buffer has its
// size), the worlds' steps, with their logs open, must not allocate at all.
// Positive controls show that the counters see allocations in this binary and
// in the simulation library.
//
// Not built into the sanitizer build's check: AddressSanitizer has its own
// allocator and interceptors, so the test skips there.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/plugin_loader.h"
#include "sim/simulation.h"
#include "sim/world_loader.h"

#if defined(__SANITIZE_ADDRESS__)
#define FATHOM_COUNTING 0
#else
#define FATHOM_COUNTING 1
#endif

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
inline void Count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if FATHOM_COUNTING
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
void __libc_free(void*);

void* malloc(size_t n) {
  Count();
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t size) {
  Count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t n) {
  Count();
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}

void* operator new(size_t n) {
  Count();
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](size_t n) { return operator new(n); }
void* operator new(size_t n, const std::nothrow_t&) noexcept {
  Count();
  return __libc_malloc(n ? n : 1);
}
void* operator new[](size_t n, const std::nothrow_t&) noexcept { return operator new(n, std::nothrow); }
void* operator new(size_t n, std::align_val_t a) {
  Count();
  if (void* p = __libc_memalign(static_cast<size_t>(a), n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { __libc_free(p); }
#endif

namespace {

namespace fs = std::filesystem;

// Allocations made by f.
template <class F>
long Allocations(F&& f) {
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations.load();
}

struct Case {
  const char* world;
  std::vector<fathom::SetOverride> sets;
};

class StepAllocations : public ::testing::TestWithParam<Case> {};

TEST(StepAllocationCounter, SeesAllocationsHereAndInTheSimulation) {
  if (!FATHOM_COUNTING) GTEST_SKIP() << "AddressSanitizer build: its allocator is not replaced";
  EXPECT_GE(Allocations([] {
              std::vector<int> v(10, 1);
              EXPECT_EQ(v[9], 1);
            }),
            1);
  EXPECT_GE(Allocations([] {
              Eigen::VectorXd x = Eigen::VectorXd::Ones(100);  // malloc, as Eigen and C plugins allocate
              EXPECT_EQ(x.sum(), 100.0);
            }),
            1);
  fathom::PluginLoader loader({FATHOM_PLUGIN_DIR});
  fathom::Simulation sim(
      fathom::LoadWorldFile(std::string(FATHOM_SOURCE_DIR) + "/worlds/thesis/e6_lawnmower_u0p3_smc.world", {}),
      &loader);
  for (int i = 0; i < 100; ++i) sim.Step();
  // The saved state is a new byte vector, and every plugin's bytes are copied into it.
  EXPECT_GE(Allocations([&] { EXPECT_GT(sim.SaveState().size(), 1000u); }), 1);
}

TEST_P(StepAllocations, NoneAfterWarmUp) {
  if (!FATHOM_COUNTING) GTEST_SKIP() << "AddressSanitizer build: its allocator is not replaced";
  const Case& c = GetParam();
  std::vector<fathom::SetOverride> sets = c.sets;
  sets.push_back({"physics.duration", "1e5"});
  fathom::PluginLoader loader({FATHOM_PLUGIN_DIR});
  fathom::Simulation sim(fathom::LoadWorldFile(std::string(FATHOM_SOURCE_DIR) + "/" + c.world, sets), &loader);
  const fs::path dir = fs::path(::testing::TempDir()) /
                       ("fathom_step_allocations_" + std::to_string(::getpid()) + "_" +
                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(dir);
  sim.OpenLogs(dir.string());
  const double step = sim.spec().step;
  // Warm-up: two simulated seconds (every plugin has run at its rate, the log buffers are sized).
  const long warm = std::lround(2.0 / step), counted = std::lround(20.0 / step);
  for (long i = 0; i < warm; ++i) ASSERT_TRUE(sim.Step());
  const long n = Allocations([&] {
    for (long i = 0; i < counted; ++i)
      if (!sim.Step()) break;
  });
  EXPECT_EQ(sim.step_count(), static_cast<uint64_t>(warm + counted));
  EXPECT_EQ(n, 0) << n << " allocations in " << counted << " steps of " << c.world;
  sim.FlushLogs();
  // The log got its rows (the steps were logged, not skipped).
  EXPECT_GT(fs::file_size(dir / "rov.csv"), 800u * sim.log_columns(0).size());
  std::error_code ec;
  fs::remove(dir / "rov.csv", ec);
  fs::remove(dir, ec);
}

const Case kCases[] = {
    {"worlds/thesis/e6_lawnmower_u0p3_smc.world", {}},
    {"worlds/thesis/e6_lawnmower_u0p3_smc.world", {{"physics.integrator", "euler"}}},
    {"worlds/thesis/e6_lawnmower_u0p3_smc.world", {{"physics.step", "0.05"}}},
    {"worlds/bluerov_closed_loop.world", {}},
    {"worlds/default.world", {}},
};
const char* const kNames[] = {"LawnmowerRk4", "LawnmowerEuler", "LawnmowerRk4Step50ms", "ClosedLoop", "Default"};
std::string CaseName(const ::testing::TestParamInfo<Case>& info) { return kNames[info.index]; }

INSTANTIATE_TEST_SUITE_P(Worlds, StepAllocations, ::testing::ValuesIn(kCases), CaseName);

}  // namespace

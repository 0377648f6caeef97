// Integration fixture: run a world given as XML text and hand the trajectory
// to assertions. The world file is written into a fresh temporary folder, so
// relative paths in it resolve against `base_dir` (default: tests/data).
//
//   auto run = fathom::testing::RunWorld(R"(<world name="w"> ... </world>)");
//   EXPECT_NEAR(run.final(0)[FATHOM_U], 1.23, 1e-9);
#ifndef FATHOM_TESTS_SUPPORT_WORLD_FIXTURE_H_
#define FATHOM_TESTS_SUPPORT_WORLD_FIXTURE_H_

#include <fathom/signals.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "sim/plugin_loader.h"
#include "sim/simulation.h"
#include "sim/world_loader.h"

namespace fathom::testing {

inline std::string SourceDir() { return FATHOM_SOURCE_DIR; }
inline std::string ModelPath(const std::string& vehicle) {
  return SourceDir() + "/models/" + vehicle + "/" + vehicle + ".urdf";
}

// A fresh, empty folder under the system temp dir.
inline std::string TempDir(const std::string& tag = "fathom_test") {
  std::string tmpl = (std::filesystem::temp_directory_path() / (tag + "_XXXXXX")).string();
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const char* d = mkdtemp(buf.data());
  return d ? std::string(d) : std::string();
}

// The whole content of a file, "" if it cannot be read.
inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The message of what `f` throws, or "" if it throws nothing.
inline std::string Catch(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

inline std::vector<std::string> TestSearchPath() {
  return {FATHOM_PLUGIN_DIR, FATHOM_TEST_PLUGIN_DIR};
}

struct Sample {
  double t;
  std::array<double, 12> state;
};

struct WorldRun {
  std::vector<std::vector<Sample>> samples;  // per vehicle, every `record_every` steps
  std::vector<std::array<double, 12>> finals;
  const std::array<double, 12>& final(int vehicle) const { return finals[vehicle]; }
};

// Writes `xml` to <tmp>/world.world and returns the path. `base_dir` replaces
// the token @DIR@ in the text (for model paths), default tests/data.
inline std::string WriteWorld(const std::string& xml, const std::string& base_dir = SourceDir() + "/tests/data") {
  std::string text = xml;
  for (size_t pos; (pos = text.find("@DIR@")) != std::string::npos;) text.replace(pos, 5, base_dir);
  for (size_t pos; (pos = text.find("@MODELS@")) != std::string::npos;) text.replace(pos, 8, SourceDir() + "/models");
  const std::string dir = TempDir();
  const std::string path = dir + "/world.world";
  std::ofstream(path) << text;
  return path;
}

// Build the simulation (throws InputError on bad input).
struct Built {
  std::unique_ptr<PluginLoader> loader;
  std::unique_ptr<Simulation> sim;
};
inline Built BuildWorld(const std::string& xml, const std::vector<SetOverride>& sets = {}) {
  Built b;
  b.loader = std::make_unique<PluginLoader>(TestSearchPath());
  const std::string path = WriteWorld(xml);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  try {
    b.sim = std::make_unique<Simulation>(LoadWorldFile(path, sets), b.loader.get());
  } catch (...) {
    std::filesystem::remove_all(dir);
    throw;
  }
  // Everything the world file names has been read by now; leave no folder behind.
  std::filesystem::remove_all(dir);
  return b;
}

// Runs to the end, sampling every `record_every` physics steps. `on_step` (if
// given) is called after each step with the simulation.
inline WorldRun RunWorld(const std::string& xml, int record_every = 100,
                         const std::function<void(const Simulation&)>& on_step = {}) {
  Built b = BuildWorld(xml);
  WorldRun run;
  const int n = b.sim->num_vehicles();
  run.samples.resize(n);
  const auto record = [&] {
    for (int i = 0; i < n; ++i) {
      Sample s;
      s.t = b.sim->time() - b.sim->spec().step;  // the state was read at the step's start
      for (int k = 0; k < 12; ++k) s.state[k] = b.sim->state(i)[k];
      run.samples[i].push_back(s);
    }
  };
  uint64_t k = 0;
  while (true) {
    const bool more = b.sim->Step();
    // After Step the state signal holds the state read at the start of that step.
    if (k % static_cast<uint64_t>(record_every) == 0) record();
    ++k;
    if (on_step) on_step(*b.sim);
    if (!more) break;
  }
  for (int i = 0; i < n; ++i) {
    std::array<double, 12> f;
    for (int j = 0; j < 12; ++j) f[j] = b.sim->state(i)[j];
    run.finals.push_back(f);
  }
  return run;
}

}  // namespace fathom::testing

#endif  // FATHOM_TESTS_SUPPORT_WORLD_FIXTURE_H_

// A sweep file (docs/sweeps.md): a base world, the parameters to vary as
// `--set` paths with their values, ranges or distributions, the design (grid,
// random or Latin hypercube), replicates over seeds and the metrics to collect
// from each run's summary.json. Read and validated like a world file: unknown,
// missing, mistyped or out-of-range input raises InputError with the file, the
// line and what was expected. Whether each path exists in the world is checked
// by the plan (sweep/plan.h), which loads the world.
//
//   <sweep name="lookahead" world="../worlds/thesis/e6_lawnmower_u1p0_smc.world">
//     <design type="grid"/>                      <!-- random | lhs: samples="50" seed="7" -->
//     <set path="physics.duration" value="60"/>  <!-- the same override in every run -->
//     <parameter path="vehicle[rov].plugin[aguiar].speed.u" values="0.3 0.6 1.0"/>
//     <parameter name="error" uniform="0.75 1.25">  <!-- one value, several paths -->
//       <target path="vehicle[rov].plugin[pid].surge.kff" scale="52"/>
//       <target path="vehicle[rov].plugin[pid].sway.kff" scale="52"/>
//     </parameter>
//     <replicates count="3" first_seed="1"/>
//     <metric name="max_xte" path="vehicles.rov.metrics.aguiar.max_cross_track"/>
//   </sweep>
#ifndef FATHOM_SWEEP_SWEEP_SPEC_H_
#define FATHOM_SWEEP_SWEEP_SPEC_H_

#include <cstdint>
#include <string>
#include <vector>

namespace fathom::sweep {

// Where a parameter's value goes: `--set path=value*scale` (scale only for numbers).
struct Target {
  std::string path;
  double scale = 1.0;
  bool scaled = false;  // scale= was given
  int line = 0;
};

struct Parameter {
  enum class Kind {
    kValues,      // values="a b c" or <value> children: a list, as text
    kLinear,      // linear="lo hi" count="n": n evenly spaced values, lo and hi included
    kLog,         // log="lo hi" count="n": n values evenly spaced in log (lo, hi > 0)
    kUniform,     // uniform="lo hi"
    kNormal,      // normal="mean std"
    kLogUniform,  // log_uniform="lo hi": log of the value uniform (lo, hi > 0)
  };
  std::string name;  // column name: name=, else the single target's path
  Kind kind = Kind::kValues;
  std::vector<std::string> values;  // kValues, as written (trimmed)
  bool numeric = true;              // every value is a number (always true for ranges and distributions)
  double a = 0.0, b = 0.0;          // lo hi, or mean std
  int count = 0;                    // kLinear, kLog
  std::vector<Target> targets;
  int line = 0;

  bool random() const { return kind == Kind::kUniform || kind == Kind::kNormal || kind == Kind::kLogUniform; }
};

// <set path= value=/>: the same override in every run.
struct FixedSet {
  std::string path, value;
  int line = 0;
};

// <metric name= path=/>: a number in summary.json, path segments joined by '.'.
struct Metric {
  std::string name, path;
  int line = 0;
};

struct SweepSpec {
  enum class Design { kGrid, kRandom, kLatinHypercube };
  std::string file;   // the sweep file as given
  std::string name;
  std::string world;  // absolute, normalised
  int world_line = 0;
  Design design = Design::kGrid;
  int design_line = 0;
  int samples = 0;          // random, lhs
  uint64_t design_seed = 0; // random, lhs
  int replicates = 1;
  bool seeds_given = false; // <replicates>: seeds first_seed ... first_seed + count - 1
  uint64_t first_seed = 0;  //   else one run per point with the world's own seed
  std::vector<FixedSet> sets;
  std::vector<Parameter> parameters;
  std::vector<Metric> metrics;
};

const char* DesignName(SweepSpec::Design d);  // "grid", "random", "lhs"

SweepSpec LoadSweepFile(const std::string& path);
// For tests: parse from a string, as if it were the file `path`.
SweepSpec LoadSweepString(const std::string& xml, const std::string& path);

}  // namespace fathom::sweep

#endif  // FATHOM_SWEEP_SWEEP_SPEC_H_

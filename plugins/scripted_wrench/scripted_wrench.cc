// scripted_wrench: the manual is plugins/scripted_wrench/schedule.h.
#include <fathom/input_file.h>
#include <fathom/marine/names.h>
#include <fathom/plugin.hpp>

#include <filesystem>
#include <sstream>
#include <set>

#include "schedule.h"

namespace {

using fathom::Params;
using fathom::ParamError;
using fathom::scripted::Segment;
using fathom::scripted::Vec6;

const std::vector<std::string> kKinds = {"constant", "step", "sine", "chirp", "prbs", "multisine", "csv"};

class ScriptedWrench {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    using fathom::Param;
    const std::string inf = "inf";
    return {
        Param("constant.from", "double", "0", "s", "start of the segment"),
        Param("constant.to", "double", inf, "s", "end of the segment (exclusive)"),
        Param("constant.wrench", "vector", "", "N, N m", "X Y Z K M N (required)", 6),
        Param("step.at", "double", "0", "s", "time of the step"),
        Param("step.wrench", "vector", "", "N, N m", "X Y Z K M N after the step (required)", 6),
        Param("sine.from", "double", "0", "s", "start"),
        Param("sine.to", "double", inf, "s", "end"),
        Param("sine.amplitude", "vector", "", "N, N m", "per-component amplitude (required)", 6),
        Param("sine.frequency", "double", "", "Hz", "frequency (required, > 0)"),
        Param("sine.phase", "double", "0", "rad", "phase at t = from"),
        Param("sine.offset", "vector", "0 0 0 0 0 0", "N, N m", "added while active", 6),
        Param("chirp.from", "double", "0", "s", "start"),
        Param("chirp.to", "double", "", "s", "end (required, finite)"),
        Param("chirp.amplitude", "vector", "", "N, N m", "per-component amplitude (required)", 6),
        Param("chirp.f0", "double", "", "Hz", "start frequency (required, > 0)"),
        Param("chirp.f1", "double", "", "Hz", "end frequency (required, > 0)"),
        Param("chirp.sweep", "string", "linear", "", "linear or log"),
        Param("prbs.from", "double", "0", "s", "start"),
        Param("prbs.to", "double", inf, "s", "end"),
        Param("prbs.amplitude", "vector", "", "N, N m", "per-component level, output is +-amplitude (required)", 6),
        Param("prbs.period", "double", "", "s", "bit time (required, > 0)"),
        Param("prbs.order", "int", "10", "", "LFSR order 2..20: the sequence repeats after 2^order - 1 bits"),
        Param("prbs.seed", "int", "0", "", "LFSR start state; 0 = derived from the world seed"),
        Param("multisine.from", "double", "0", "s", "start"),
        Param("multisine.to", "double", inf, "s", "end"),
        Param("multisine.amplitude", "vector", "", "N, N m", "per-tone, per-component amplitude (required)", 6),
        Param("multisine.frequencies", "vector", "", "Hz", "tone frequencies (required, > 0)"),
        Param("csv.file", "string", "", "", "CSV with columns t,X,Y,Z,K,M,N; relative to the world file (required)"),
        Param("csv.offset", "double", "0", "s", "time shift: the row at t plays at t + offset"),
        Param("csv.interpolate", "string", "linear", "", "linear or hold"),
    };
  }

  void Configure(const Params& params, fathom::Host& host) {
    host_seed_ = bits_seed_ = host.seed();
    world_dir_ = std::filesystem::path(host.world().world_path).parent_path().string();
    for (const std::string& kind : kKinds)
      for (const Params& g : params.Groups(kind)) Add(kind, g);
  }

  // The output is a function of t and of the PRBS sequences. Those without a
  // seed= of their own come from the host seed, so that seed is the running
  // state: a state loaded into an instance configured with another seed (a
  // checkpoint restored into another run) brings the sequences' seed along.
  template <class S>
  void State(S& s) {
    s(host_seed_);
  }

  // Rebuild the host-seeded PRBS sequences from the new seed, as Configure would.
  void Reset(uint64_t seed) {
    host_seed_ = seed;
    RebuildSeededPrbs();
  }

  void Step(const fathom::StepInfo& info) {
    RebuildSeededPrbs();  // only after a load_state from another seed
    const Vec6 w = schedule_.Evaluate(info.t);
    for (int i = 0; i < 6; ++i) info.wrench_out[i] = w[i];
  }

 private:
  // Errors name the full key ("sine.frequency") and the element's line.
  static void Check(bool ok, const Params& g, const std::string& kind, const std::string& key,
                    const std::string& expected) {
    if (!ok)
      throw ParamError(kind + "." + key, g.Line(key),
                       "<" + kind + " " + key + ">: expected " + expected + ", got '" + g.String(key) + "'");
  }
  static Vec6 Vec(const Params& g, const std::string& kind, const std::string& key, bool required,
                  const Vec6& def = {}) {
    if (!g.Has(key)) {
      if (required) throw ParamError(kind + "." + key, g.line(), "<" + kind + ">: missing required '" + key + "'");
      return def;
    }
    const std::vector<double> v = g.Vector(key, {}, 6);
    Vec6 out;
    for (int i = 0; i < 6; ++i) out[i] = v[i];
    return out;
  }
  static double Req(const Params& g, const std::string& kind, const std::string& key) {
    if (!g.Has(key)) throw ParamError(kind + "." + key, g.line(), "<" + kind + ">: missing required '" + key + "'");
    return g.Double(key, 0.0);
  }

  void Add(const std::string& kind, const Params& g) {
    Segment s;
    s.from = g.Double(kind == "step" ? "at" : "from", 0.0);
    s.to = g.Double("to", std::numeric_limits<double>::infinity());
    if (kind != "csv") Check(s.to > s.from, g, kind, "to", "a time after from=" + fathom::FormatDouble(s.from));
    if (kind == "constant" || kind == "step") {
      s.kind = Segment::Kind::kConstant;
      s.amplitude = Vec(g, kind, "wrench", true);
    } else if (kind == "sine") {
      s.kind = Segment::Kind::kSine;
      s.amplitude = Vec(g, kind, "amplitude", true);
      s.offset = Vec(g, kind, "offset", false);
      s.frequency = Req(g, kind, "frequency");
      s.phase = g.Double("phase", 0.0);
      Check(s.frequency > 0, g, kind, "frequency", "a frequency > 0 Hz");
    } else if (kind == "chirp") {
      s.kind = Segment::Kind::kChirp;
      s.amplitude = Vec(g, kind, "amplitude", true);
      s.f0 = Req(g, kind, "f0");
      s.f1 = Req(g, kind, "f1");
      Check(std::isfinite(s.to), g, kind, "to", "a finite end time (the sweep rate depends on it)");
      Check(s.f0 > 0, g, kind, "f0", "a frequency > 0 Hz");
      Check(s.f1 > 0, g, kind, "f1", "a frequency > 0 Hz");
      const std::string sweep = g.String("sweep", "linear");
      Check(sweep == "linear" || sweep == "log", g, kind, "sweep", "linear or log");
      s.log_sweep = sweep == "log";
      if (s.log_sweep && s.f0 == s.f1) s.log_sweep = false;  // constant frequency: same as linear
    } else if (kind == "prbs") {
      s.kind = Segment::Kind::kPrbs;
      s.amplitude = Vec(g, kind, "amplitude", true);
      s.period = Req(g, kind, "period");
      Check(s.period > 0, g, kind, "period", "a bit time > 0 s");
      const int order = g.Int("order", 10);
      Check(order >= 2 && order <= 20, g, kind, "order", "an integer from 2 to 20");
      const int seed = g.Int("seed", 0);
      Check(seed >= 0, g, kind, "seed", "an integer >= 0");
      // Each PRBS segment gets its own start state from the world seed.
      uint64_t state = static_cast<uint64_t>(seed);
      if (seed == 0) {
        seeded_prbs_.push_back({schedule_.size(), order, ++prbs_count_});
        state = PrbsStart(prbs_count_);
      }
      s.bits = fathom::scripted::PrbsSequence(order, state);
    } else if (kind == "multisine") {
      s.kind = Segment::Kind::kMultisine;
      s.amplitude = Vec(g, kind, "amplitude", true);
      if (!g.Has("frequencies"))
        throw ParamError("multisine.frequencies", g.line(), "<multisine>: missing required 'frequencies'");
      s.freqs = g.Vector("frequencies", {});
      for (double f : s.freqs) Check(f > 0, g, kind, "frequencies", "frequencies > 0 Hz");
      fathom::scripted::SchroederPhases(&s);
    } else if (kind == "csv") {
      s.kind = Segment::Kind::kTable;
      s.from = g.Double("offset", 0.0);
      const std::string interp = g.String("interpolate", "linear");
      Check(interp == "linear" || interp == "hold", g, kind, "interpolate", "linear or hold");
      s.hold = interp == "hold";
      if (!g.Has("file")) throw ParamError("csv.file", g.line(), "<csv>: missing required 'file'");
      LoadTable(g, &s);
    }
    schedule_.Add(std::move(s));
  }

  // LFSR start state of the count-th (1-based) PRBS segment seeded from the host.
  uint64_t PrbsStart(int count) const { return (host_seed_ >> 7) + 977 * count; }

  // The host-seeded sequences for host_seed_, unless they are already.
  void RebuildSeededPrbs() {
    if (bits_seed_ == host_seed_) return;
    for (const SeededPrbs& p : seeded_prbs_)
      schedule_.segment(p.segment).bits = fathom::scripted::PrbsSequence(p.order, PrbsStart(p.count));
    bits_seed_ = host_seed_;
  }

  void LoadTable(const Params& g, Segment* s) const {
    std::filesystem::path p = g.String("file");
    if (p.is_relative()) p = std::filesystem::path(world_dir_) / p;
    const std::string path = p.lexically_normal().string();
    const auto fail = [&](int line, const std::string& m) {
      throw ParamError("csv.file", g.Line("file"), path + (line > 0 ? ":" + std::to_string(line) : "") + ": " + m);
    };
    std::string text;
    constexpr fathom::InputFileKind kWrenchFile{"wrench file", fathom::kMaxDataFileBytes};
    const std::string problem = fathom::ReadInputFile(path, kWrenchFile, &text);
    if (!problem.empty()) fail(0, problem);
    std::istringstream in(text);
    std::string line;
    int n = 0;
    std::vector<std::string> expected = {"t"};  // t X Y Z K M N
    expected.insert(expected.end(), fathom::marine::kWrenchNames.begin(), fathom::marine::kWrenchNames.end());
    while (std::getline(in, line)) {
      ++n;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty()) continue;
      std::vector<std::string> cells;
      size_t start = 0;
      while (true) {
        const size_t c = line.find(',', start);
        cells.push_back(line.substr(start, c == std::string::npos ? std::string::npos : c - start));
        if (c == std::string::npos) break;
        start = c + 1;
      }
      for (std::string& c : cells) {
        while (!c.empty() && c.front() == ' ') c.erase(c.begin());
        while (!c.empty() && c.back() == ' ') c.pop_back();
      }
      if (n == 1) {
        if (cells != expected) fail(n, "expected the header row t,X,Y,Z,K,M,N");
        continue;
      }
      if (cells.size() != 7) fail(n, "expected 7 values, got " + std::to_string(cells.size()));
      double v[7];
      for (int i = 0; i < 7; ++i)
        if (!fathom::ParseNumber(cells[i], &v[i])) fail(n, "'" + cells[i] + "' is not a number");
      if (!s->times.empty() && v[0] <= s->times.back()) fail(n, "times must increase");
      s->times.push_back(v[0]);
      s->rows.push_back({v[1], v[2], v[3], v[4], v[5], v[6]});
    }
    if (s->times.empty()) fail(0, "the wrench file has no data rows");
  }

  // A PRBS segment whose start state comes from the host seed.
  struct SeededPrbs {
    size_t segment;  // index in schedule_
    int order;
    int count;       // 1-based among such segments
  };

  fathom::scripted::Schedule schedule_;
  uint64_t host_seed_ = 0;  // the seed of the host-seeded PRBS sequences (running state)
  uint64_t bits_seed_ = 0;  // the seed they were built from
  int prbs_count_ = 0;
  std::vector<SeededPrbs> seeded_prbs_;
  std::string world_dir_;
};

}  // namespace

FATHOM_PLUGIN_DOFS(ScriptedWrench, "scripted_wrench", FATHOM_KIND_CONTROLLER, "1.0.0",
                   "body wrench from a schedule: constant, step, sine, chirp, PRBS, multisine, CSV", "all")

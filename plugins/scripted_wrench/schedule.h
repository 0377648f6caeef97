// scripted_wrench — a controller-kind plugin that commands a body wrench from a
// time schedule. Open-loop validation and system identification use it.
//
// Output: tau = sum over segments of s_i(t), body FRD at the body origin,
// components X Y Z (N) and K M N (N m). A segment contributes only while
// from <= t < to. Every amplitude is a 6-vector (one value per component), so
// "0 0 0 0 0 1" is a yaw moment only.
//
// Segments (child elements of <plugin file="scripted_wrench">, any number,
// summed):
//   <constant from to wrench/>                     s = wrench
//   <step at wrench/>                              s = wrench for t >= at
//   <sine from to amplitude frequency phase offset/>
//        s = offset + amplitude sin(2 pi f (t - from) + phase)
//   <chirp from to amplitude f0 f1 sweep="linear|log"/>
//        s = amplitude sin(phi(t - from)); linear: phi = 2 pi (f0 T' + (f1 - f0) T'^2 / (2 T)),
//        log: phi = 2 pi f0 T (k^(T'/T) - 1) / ln k, k = f1/f0, T = to - from (finite)
//   <prbs from to amplitude period order seed/>
//        s = +-amplitude from a maximum-length LFSR of `order` bits (period
//        2^order - 1 bits), each bit held `period` seconds; seed 0 = from the
//        world seed
//   <multisine from to amplitude frequencies/>
//        s = amplitude sum_k cos(2 pi f_k (t - from) + phi_k), Schroeder phases
//        phi_k = -pi k (k - 1) / K (low crest factor)
//   <csv file offset interpolate="linear|hold"/>
//        columns t,X,Y,Z,K,M,N (header row required); t is shifted by offset;
//        outside the file's time span the segment contributes nothing. The
//        file must be a regular file of at most 256 MiB (<fathom/input_file.h>:
//        a FIFO or a device is refused at configure time, never read)
// Times in s, frequencies in Hz, phases in rad. from defaults to 0, to to
// forever (chirp needs a finite to).
//
// Example (the thesis's open-loop surge test plus a yaw excitation):
//   <plugin file="scripted_wrench" rate="100" dofs="all">
//     <constant from="0" to="30" wrench="20 0 0 0 0 0"/>
//     <sine from="10" amplitude="0 0 0 0 0 0.5" frequency="0.1"/>
//     <prbs from="40" to="100" amplitude="0 5 0 0 0 0" period="0.5" order="9"/>
//   </plugin>
#ifndef FATHOM_PLUGINS_SCRIPTED_WRENCH_SCHEDULE_H_
#define FATHOM_PLUGINS_SCRIPTED_WRENCH_SCHEDULE_H_

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace fathom::scripted {

using Vec6 = std::array<double, 6>;

struct Segment {
  enum class Kind { kConstant, kSine, kChirp, kPrbs, kMultisine, kTable };
  Kind kind = Kind::kConstant;
  double from = 0.0;
  double to = std::numeric_limits<double>::infinity();
  Vec6 amplitude{};  // constant: the wrench
  Vec6 offset{};
  double frequency = 0.0, phase = 0.0;  // sine
  double f0 = 0.0, f1 = 0.0;            // chirp
  bool log_sweep = false;
  double period = 0.0;                  // prbs bit time
  std::vector<int8_t> bits;             // prbs, +1/-1, one LFSR period
  std::vector<double> freqs, phases;    // multisine
  std::vector<double> times;            // table, increasing
  std::vector<Vec6> rows;
  bool hold = false;
};

// Taps of maximum-length Fibonacci LFSRs, orders 2..20 (Xilinx XAPP052).
inline std::vector<int> LfsrTaps(int order) {
  static const std::vector<std::vector<int>> kTaps = {
      {},        {},        {2, 1},        {3, 2},        {4, 3},  {5, 3},  {6, 5},
      {7, 6},    {8, 6, 5, 4}, {9, 5},     {10, 7},       {11, 9}, {12, 6, 4, 1}, {13, 4, 3, 1},
      {14, 5, 3, 1}, {15, 14}, {16, 15, 13, 4}, {17, 14}, {18, 11}, {19, 6, 2, 1}, {20, 17}};
  if (order < 2 || order > 20) throw std::invalid_argument("PRBS order must be 2..20");
  return kTaps[order];
}

// One full period (2^order - 1 bits) of the sequence, as +1/-1. `state` must be
// nonzero in its low `order` bits (zero is replaced by 1).
inline std::vector<int8_t> PrbsSequence(int order, uint64_t state) {
  const std::vector<int> taps = LfsrTaps(order);
  const uint64_t mask = (uint64_t{1} << order) - 1;
  state &= mask;
  if (state == 0) state = 1;
  const size_t n = static_cast<size_t>(mask);
  std::vector<int8_t> out(n);
  for (size_t i = 0; i < n; ++i) {
    out[i] = ((state >> (order - 1)) & 1u) ? 1 : -1;
    uint64_t fb = 0;
    for (int t : taps) fb ^= (state >> (t - 1)) & 1u;
    state = ((state << 1) | fb) & mask;
  }
  return out;
}

inline void SchroederPhases(Segment* s) {
  const double K = static_cast<double>(s->freqs.size());
  s->phases.resize(s->freqs.size());
  for (size_t k = 0; k < s->freqs.size(); ++k) {
    const double kk = static_cast<double>(k + 1);
    s->phases[k] = -M_PI * kk * (kk - 1.0) / K;
  }
}

// Scalar shape of a segment at local time tau = t - from (amplitude applied by
// the caller), or the table row.
inline double Shape(const Segment& s, double tau) {
  constexpr double kTwoPi = 2.0 * M_PI;
  switch (s.kind) {
    case Segment::Kind::kConstant: return 1.0;
    case Segment::Kind::kSine: return std::sin(kTwoPi * s.frequency * tau + s.phase);
    case Segment::Kind::kChirp: {
      const double T = s.to - s.from;
      if (s.log_sweep) {
        const double k = s.f1 / s.f0;
        return std::sin(kTwoPi * s.f0 * T * (std::pow(k, tau / T) - 1.0) / std::log(k));
      }
      return std::sin(kTwoPi * (s.f0 * tau + 0.5 * (s.f1 - s.f0) * tau * tau / T));
    }
    case Segment::Kind::kPrbs: {
      const auto i = static_cast<size_t>(std::floor(tau / s.period)) % s.bits.size();
      return s.bits[i];
    }
    case Segment::Kind::kMultisine: {
      double sum = 0.0;
      for (size_t k = 0; k < s.freqs.size(); ++k) sum += std::cos(kTwoPi * s.freqs[k] * tau + s.phases[k]);
      return sum;
    }
    case Segment::Kind::kTable: return 1.0;
  }
  return 0.0;
}

class Schedule {
 public:
  void Add(Segment s) { segments_.push_back(std::move(s)); }
  size_t size() const { return segments_.size(); }
  // Segment i, to rebuild what configure derived from the seed (PRBS bits).
  Segment& segment(size_t i) { return segments_.at(i); }

  Vec6 Evaluate(double t) const {
    Vec6 out{};
    for (const Segment& s : segments_) {
      if (s.kind == Segment::Kind::kTable) {
        AddTable(s, t, &out);
        continue;
      }
      if (t < s.from || t >= s.to) continue;
      const double shape = Shape(s, t - s.from);
      for (int i = 0; i < 6; ++i) out[i] += s.offset[i] + s.amplitude[i] * shape;
    }
    return out;
  }

 private:
  static void AddTable(const Segment& s, double t, Vec6* out) {
    const double local = t - s.from;  // from = offset for tables
    if (s.times.empty() || local < s.times.front() || local > s.times.back()) return;
    // Binary search for the row at or before `local`.
    size_t lo = 0, hi = s.times.size() - 1;
    while (hi - lo > 1) {
      const size_t mid = (lo + hi) / 2;
      (s.times[mid] <= local ? lo : hi) = mid;
    }
    if (s.times[hi] <= local) lo = hi;
    if (s.hold || lo + 1 >= s.times.size()) {
      for (int i = 0; i < 6; ++i) (*out)[i] += s.rows[lo][i];
      return;
    }
    const double a = (local - s.times[lo]) / (s.times[lo + 1] - s.times[lo]);
    for (int i = 0; i < 6; ++i) (*out)[i] += s.rows[lo][i] + a * (s.rows[lo + 1][i] - s.rows[lo][i]);
  }

  std::vector<Segment> segments_;
};

}  // namespace fathom::scripted

#endif  // FATHOM_PLUGINS_SCRIPTED_WRENCH_SCHEDULE_H_

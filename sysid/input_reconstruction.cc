#include "sysid/input_reconstruction.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fathom::sysid {

const char* ReconstructionName(InputReconstruction r) {
  switch (r) {
    case InputReconstruction::kHold: return "hold";
    case InputReconstruction::kLinear: return "linear";
    case InputReconstruction::kBandLimited: return "bandlimited";
  }
  return "?";
}

InputReconstruction ParseReconstruction(const std::string& s) {
  if (s == "hold" || s == "zoh") return InputReconstruction::kHold;
  if (s == "linear") return InputReconstruction::kLinear;
  if (s == "bandlimited") return InputReconstruction::kBandLimited;
  throw std::invalid_argument("expected hold, linear or bandlimited, got '" + s + "'");
}

namespace {

constexpr long kPoints = 12;  // Lagrange nodes (degree 11)

}  // namespace

InputTable::InputTable(const LogData& log, InputReconstruction r, double max_step, int refine) : r_(r) {
  const size_t n = log.t.size();
  offset_.assign(n, 0);
  // The segment of each sample: the sinc never reaches across a gap.
  std::vector<size_t> seg_begin(n, 0), seg_end(n, n);
  for (size_t s = 0; s < log.segment_begin.size(); ++s) {
    const size_t b = log.segment_begin[s];
    const size_t e = s + 1 < log.segment_begin.size() ? log.segment_begin[s + 1] : n;
    for (size_t k = b; k < e; ++k) seg_begin[k] = b, seg_end[k] = e;
  }
  size_t total = 0;
  for (size_t k = 0; k + 1 < n; ++k) {
    offset_[k] = total;
    const double dt = log.t[k + 1] - log.t[k];
    const int sub = std::max(1, refine) * std::max(1, static_cast<int>(std::ceil(dt / max_step - 1e-9)));
    total += 2 * sub + 1;
  }
  if (n > 0) offset_[n - 1] = total;
  values_.assign(total, {});
  for (size_t k = 0; k + 1 < n; ++k) {
    const int m = 2 * Substeps(k);
    for (int j = 0; j <= m; ++j) {
      const double f = static_cast<double>(j) / m;
      std::array<double, 6>& out = values_[offset_[k] + j];
      switch (r) {
        case InputReconstruction::kHold:
          out = log.tau[k];
          break;
        case InputReconstruction::kLinear:
          for (int i = 0; i < 6; ++i) out[i] = log.tau[k][i] + f * (log.tau[k + 1][i] - log.tau[k][i]);
          break;
        case InputReconstruction::kBandLimited: {
          if (f == 0.0 || f == 1.0) {  // the samples themselves
            out = log.tau[f == 0.0 ? k : k + 1];
            break;
          }
          out.fill(0.0);
          // The kPoints samples around the interval, shifted to stay inside
          // the segment (fewer when the segment is shorter).
          const long lo = static_cast<long>(seg_begin[k]), hi = static_cast<long>(seg_end[k]) - 1;
          const long m = std::min(kPoints, hi - lo + 1);
          long first = static_cast<long>(k) - (m / 2 - 1);
          first = std::clamp(first, lo, hi - m + 1);
          const double x = static_cast<double>(k) + f;
          for (long i = first; i < first + m; ++i) {
            double w = 1.0;
            for (long j = first; j < first + m; ++j)
              if (j != i) w *= (x - static_cast<double>(j)) / static_cast<double>(i - j);
            for (int d = 0; d < 6; ++d) out[d] += w * log.tau[static_cast<size_t>(i)][d];
          }
          break;
        }
      }
    }
  }
}

}  // namespace fathom::sysid

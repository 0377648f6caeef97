#include "sysid/identify.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim/error.h"
#include "sysid/equation_error.h"

namespace fathom::sysid {
namespace {

std::string Fmt(double v, int prec = 3) {
  std::ostringstream s;
  s.precision(prec);
  s << v;
  return s.str();
}

struct Moments {
  double mean = 0, std = 0, rms = 0;
};
Moments ChannelMoments(const LogData& log, int c, size_t from, size_t to) {
  Moments m;
  if (to <= from) return m;
  double s = 0, ss = 0;
  for (size_t k = from; k < to; ++k) s += log.x[k][c], ss += log.x[k][c] * log.x[k][c];
  const double n = static_cast<double>(to - from);
  m.mean = s / n;
  m.rms = std::sqrt(ss / n);
  m.std = std::sqrt(std::max(0.0, ss / n - m.mean * m.mean));
  return m;
}

}  // namespace

std::map<std::string, double> GzValues(const IdentifyResult& r) {
  std::map<std::string, double> out;
  // Parameters the log does not determine keep the model file's values.
  for (const ParamResult& p : r.params)
    if (p.free && p.identifiable && !p.gz.empty()) out[p.gz] = p.value;
  return out;
}

IdentifyResult Identify(const LogData& log, const ModelPrior& prior, const IdentifyOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  IdentifyResult res;
  FitProblem p;
  p.log = &log;
  p.prior = &prior;
  p.spec = MakeProblemSpec(options.structure, options.dofs, options.estimate);
  p.max_step = options.max_step;
  if (!options.hold.empty() && options.hold != "zoh" && options.hold != "linear")
    throw std::invalid_argument("--hold: expected zoh or linear, got '" + options.hold + "'");
  p.linear_hold = options.hold.empty() ? log.input.rfind("tau", 0) != 0 : options.hold == "linear";
  res.spec = p.spec;

  // Data sufficiency.
  const size_t n = log.t.size();
  if (n < 30)
    throw InputError(log.path, 0, "too short to identify: " + std::to_string(n) +
                                      " usable samples (need at least 30; " + std::to_string(log.skipped_nan) +
                                      " rows skipped for NaN/empty values)");
  if (!(options.holdout >= 0.0 && options.holdout < 0.9))
    throw std::invalid_argument("--holdout: expected a fraction in [0, 0.9), got " + Fmt(options.holdout));
  p.fit_end = n - static_cast<size_t>(std::floor(options.holdout * static_cast<double>(n)));
  if (n - p.fit_end < 10) p.fit_end = n;
  const double fit_span = log.t[p.fit_end - 1] - log.t[0];
  OutputErrorOptions oe = options.oe;
  if (p.fit_end < 40 || fit_span < 2.0)
    throw InputError(log.path, 0, "too short to identify: the fitted part spans " + Fmt(fit_span) +
                                      " s in " + std::to_string(p.fit_end) + " samples (need at least 2 s and 40 samples)");
  if (fit_span < 2.0 * oe.window) {
    oe.window = fit_span / 2.0;
    res.warnings.push_back("the log is short: multiple-shooting window reduced to " + Fmt(oe.window) + " s");
  }
  res.fit_samples = p.fit_end;
  res.holdout_samples = n - p.fit_end;
  if (p.fit_end < n) res.holdout_t0 = log.t[p.fit_end];
  else res.warnings.push_back("no held-out tail (too few samples): fit quality is measured on the fitted part only");

  // Parameters of this structure and the excitation check.
  std::array<bool, kNumTheta> free = p.spec.free;
  std::array<std::string, kNumTheta> note;
  std::array<double, 8>& noise = p.noise;
  for (int c = 0; c < 8; ++c) noise[c] = NoiseSigma(log, c, p.fit_end);
  bool any_excited = false;
  std::string flat;
  for (int i = 0; i < 6; ++i) {
    if (!p.spec.dofs[i]) continue;
    const Moments m = ChannelMoments(log, i, 0, p.fit_end);
    const bool excited = m.std > 5.0 * noise[i] && m.std > 1e-6;
    any_excited |= excited;
    if (!excited) {
      flat += std::string(flat.empty() ? "" : ", ") + kStateNames[i] + " (std " + Fmt(m.std) + " " +
              kStateUnits[i] + ", noise " + Fmt(noise[i]) + ")";
      for (int kind = 0; kind < 3; ++kind) {
        free[HydroIndex(kind, i)] = false;
        note[HydroIndex(kind, i)] = std::string("not identifiable: no excitation in ") + kStateNames[i] +
                                    "; kept at the model's value";
      }
    }
  }
  if (!any_excited)
    throw InputError(log.path, 0, "nothing to identify: no fitted velocity is excited: " + flat +
                                      ". Drive the vehicle with steps, multisines or PRBS (worlds/sysid/)");
  if (!flat.empty()) res.warnings.push_back("not excited, parameters kept at the model's values: " + flat);
  // Integrated and fitted: the excited DOFs (the others keep their logged
  // values), and roll and pitch when the structure integrates them and p or q moves.
  for (int i = 0; i < 6; ++i) p.modelled[i] = p.spec.dofs[i] && free[HydroIndex(1, i)];
  p.modelled[6] = p.modelled[7] = p.spec.integrate_attitude && (p.modelled[3] || p.modelled[4]);
  for (int i = 0; i < 8; ++i)
    if (p.modelled[i]) p.channels.push_back(i);
  for (int i = 0; i < kNumTheta; ++i)
    if (free[i]) p.free.push_back(i);

  // 2. Equation error, 3. output error.
  const EquationErrorResult ee = EquationErrorEstimate(p, prior.theta, options.smoothing);
  res.ee_iterations = ee.iterations;
  OutputErrorResult oer = OutputErrorFit(&p, ee.theta, oe);
  res.oe_iterations = oer.iterations;
  res.windows = oer.windows;
  res.converged = oer.converged;
  res.solver_report = oer.solver_report;
  res.residual_variance = oer.residual_variance;
  res.covariance_ok = oer.covariance_ok;
  if (!oer.converged) res.warnings.push_back("Ceres stopped before convergence: " + oer.solver_report);

  // 4. Parameters, uncertainty, identifiability.
  const auto& info = Parameters();
  std::vector<int> pos(kNumTheta, -1);
  for (size_t k = 0; k < p.free.size(); ++k) pos[p.free[k]] = static_cast<int>(k);
  const size_t nf = p.free.size();
  res.correlation = Eigen::MatrixXd::Identity(nf, nf);
  if (oer.covariance_ok)
    for (size_t a = 0; a < nf; ++a)
      for (size_t b = 0; b < nf; ++b)
        res.correlation(a, b) = oer.covariance(a, b) / std::sqrt(oer.covariance(a, a) * oer.covariance(b, b));
  for (int i = 0; i < kNumTheta; ++i) {
    const bool in_structure = p.spec.free[i];
    if (!in_structure) continue;
    ParamResult r;
    r.index = i;
    r.name = info[i].name;
    r.gz = info[i].gz;
    r.unit = info[i].unit;
    r.prior = prior.theta[i];
    r.free = free[i];
    r.value = free[i] ? oer.theta[i] : prior.theta[i];
    r.initial = free[i] ? ee.theta[i] : prior.theta[i];
    r.note = note[i];
    if (!free[i]) {
      r.identifiable = false;
    } else if (!oer.covariance_ok) {
      r.identifiable = false;
      r.note = "not identifiable: the information matrix is singular for this excitation";
    } else {
      const int k = pos[i];
      r.std_error = std::sqrt(std::max(0.0, oer.covariance(k, k)));
      r.lo = r.value - 1.96 * r.std_error;
      r.hi = r.value + 1.96 * r.std_error;
      const double rel = r.std_error / std::max(std::fabs(r.value), 1e-300);
      r.well_determined = rel <= 0.05;
      if (rel > 0.5) {
        r.identifiable = false;
        r.note = "not identifiable from this excitation: relative standard error " + Fmt(100.0 * rel, 2) + " %";
      } else if (!r.well_determined) {
        r.note = "poorly determined by this excitation: relative standard error " + Fmt(100.0 * rel, 2) + " %";
      }
      // Strong correlations are reported, not flagged: the standard error
      // already includes them (e.g. the Munk moment fixes Xudot - Yvdot far
      // better than either, which correlates them strongly and harmlessly).
      for (size_t b = 0; b < nf; ++b) {
        if (static_cast<int>(b) == k || !(std::fabs(res.correlation(k, b)) > 0.95)) continue;
        r.note += std::string(r.note.empty() ? "" : "; ") + "correlation " + Fmt(res.correlation(k, b), 3) +
                  " with " + info[p.free[b]].name;
      }
    }
    if (r.free) res.free.push_back(static_cast<int>(res.params.size()));
    res.params.push_back(r);
  }

  // 5. Validation by window simulation from the logged state.
  res.t = log.t;
  res.measured = log.x;
  res.simulated.assign(n, {});
  for (auto& row : res.simulated) row.fill(NAN);
  std::vector<std::array<double, 8>> sim;
  std::array<double, 8> ss_fit{}, ss_hold{};
  for (int part = 0; part < 2; ++part) {
    const size_t from = part == 0 ? 0 : p.fit_end, to = part == 0 ? p.fit_end : n;
    if (to <= from) continue;
    for (const Window& w : MakeWindows(log, from, to, oe.window)) {
      SimulateWindow(p, oer.theta, w, log.x[w.begin], &sim);
      res.window_starts.push_back(log.t[w.begin]);
      for (size_t k = w.begin; k < w.end; ++k) {
        res.simulated[k] = sim[k - w.begin];
        for (int c : p.channels) {
          const double e = sim[k - w.begin][c] - log.x[k][c];
          (part == 0 ? ss_fit : ss_hold)[c] += e * e;
        }
      }
    }
  }
  res.adequate = true;
  std::string bad;
  for (int c : p.channels) {
    ChannelFit f;
    f.entry = c;
    f.name = kStateNames[c];
    f.noise = noise[c];
    const Moments mf = ChannelMoments(log, c, 0, p.fit_end);
    f.rms = mf.rms;
    f.rmse_fit = std::sqrt(ss_fit[c] / static_cast<double>(p.fit_end));
    f.nrmse_fit = mf.std > 0 ? f.rmse_fit / mf.std : NAN;
    double rmse = f.rmse_fit, sd = mf.std;
    if (p.fit_end < n) {
      const Moments mh = ChannelMoments(log, c, p.fit_end, n);
      f.rmse_holdout = std::sqrt(ss_hold[c] / static_cast<double>(n - p.fit_end));
      f.nrmse_holdout = mh.std > 0 ? f.rmse_holdout / mh.std : NAN;
      rmse = f.rmse_holdout;
      sd = mh.std;
      if (!(mh.std > 5.0 * f.noise))
        res.warnings.push_back("the held-out tail barely moves in " + f.name + " (std " + Fmt(mh.std) + " " +
                               kStateUnits[c] + ", noise " + Fmt(f.noise) +
                               "): its NRMSE says little; end the log with excitation or choose --holdout");
    }
    f.adequate = rmse <= 2.0 * f.noise + 0.02 * sd;
    if (!f.adequate) {
      res.adequate = false;
      bad += std::string(bad.empty() ? "" : ", ") + f.name + " (RMSE " + Fmt(rmse) + " " + kStateUnits[c] +
             ", noise " + Fmt(f.noise) + ")";
    }
    res.channels.push_back(f);
  }
  if (res.adequate) {
    res.verdict = "adequate: on the held-out data the simulated velocities stay within the measurement noise";
  } else {
    res.verdict = std::string("INADEQUATE: the ") + StructureName(p.spec.structure) +
                  " structure does not explain " + bad + "; the errors are well above the noise level" +
                  (p.spec.structure == Structure::kDecoupled
                       ? " (coupled motion? try --structure coupled3 or fossen6)"
                       : p.spec.structure == Structure::kCoupled3 ? " (heave/roll/pitch motion? try --structure fossen6)"
                                                                   : "");
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

}  // namespace fathom::sysid

#include "sysid/identify.h"

#include <chrono>
#include <cstdlib>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim/error.h"
#include "sysid/equation_error.h"
#include "sysid/input_reconstruction.h"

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

namespace {

// R^T (NED -> body) at each sample from the logged roll and pitch (0 for the
// planar coupled3) and the logged heading, else the heading integrated from
// the rates (trapezoidal, restarting at 0 in each segment: a fitted current's
// direction is then relative to the initial heading).
std::vector<std::array<double, 9>> CurrentRotations(const LogData& log, bool planar) {
  const size_t n = log.t.size();
  std::vector<double> yaw = log.yaw;
  if (yaw.size() != n) {
    yaw.assign(n, 0.0);
    size_t seg = 0;
    for (size_t k = 1; k < n; ++k) {
      if (seg + 1 < log.segment_begin.size() && k == log.segment_begin[seg + 1]) {
        ++seg;
        yaw[k] = 0.0;
        continue;
      }
      auto rate = [&](size_t j) {
        const double roll = planar ? 0.0 : log.x[j][6], pitch = planar ? 0.0 : log.x[j][7];
        return planar ? log.x[j][5]
                      : (std::sin(roll) * log.x[j][4] + std::cos(roll) * log.x[j][5]) / std::cos(pitch);
      };
      yaw[k] = yaw[k - 1] + 0.5 * (log.t[k] - log.t[k - 1]) * (rate(k) + rate(k - 1));
    }
  }
  std::vector<std::array<double, 9>> out(n);
  for (size_t k = 0; k < n; ++k) {
    const double roll = planar ? 0.0 : log.x[k][6], pitch = planar ? 0.0 : log.x[k][7];
    const double cf = std::cos(roll), sf = std::sin(roll), ct = std::cos(pitch), st = std::sin(pitch);
    const double cp = std::cos(yaw[k]), sp = std::sin(yaw[k]);
    const double R[3][3] = {{cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st},
                            {sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf},
                            {-st, ct * sf, ct * cf}};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) out[k][3 * i + j] = R[j][i];
  }
  return out;
}

// One independently fitted group of DOFs (all of them but for decoupled).
struct Group {
  FitProblem p;
  EquationErrorResult ee;
  OutputErrorResult oe;
  std::vector<InputTable> tables;
  std::vector<InputReconstruction> order;
};

std::string Names(const std::vector<std::string>& v) {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + v[i];
  return out;
}

}  // namespace

IdentifyResult Identify(const LogData& log, const ModelPrior& prior, const IdentifyOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  IdentifyResult res;
  FitProblem p;
  p.log = &log;
  p.prior = &prior;
  EstimateOptions estimate = options.estimate;
  Theta base = prior.theta;
  res.current = "none";
  if (options.current == "fit") {
    estimate.current = true;
    res.current = "fitted";
  } else if (!options.current.empty() && options.current != "none") {
    std::stringstream in(options.current);
    std::vector<double> v;
    for (std::string tok; std::getline(in, tok, ',');) {
      char* end = nullptr;
      const double x = std::strtod(tok.c_str(), &end);
      if (tok.empty() || *end != '\0' || !std::isfinite(x) || std::fabs(x) > 3.0)
        throw std::invalid_argument("--current: expected fit, none or N,E[,D] in m/s (|v| <= 3), got '" +
                                    options.current + "'");
      v.push_back(x);
    }
    if (v.size() < 2 || v.size() > 3)
      throw std::invalid_argument("--current: expected fit, none or N,E[,D] in m/s, got '" + options.current + "'");
    for (size_t i = 0; i < v.size(); ++i) base[kCurrentN + i] = v[i];
    res.current = "given";
  }
  p.spec = MakeProblemSpec(options.structure, options.dofs, estimate);
  p.max_step = options.max_step;
  std::vector<InputReconstruction> order;
  if (options.input_model.empty() || options.input_model == "auto") {
    // The likelier one first (it is fitted fully, the others checked from
    // it): a logged wrench is most often a continuous signal sampled.
    if (log.input.rfind("tau", 0) == 0)
      order = {InputReconstruction::kBandLimited, InputReconstruction::kHold, InputReconstruction::kLinear};
    else
      order = {InputReconstruction::kLinear, InputReconstruction::kBandLimited, InputReconstruction::kHold};
  } else {
    order = {ParseReconstruction(options.input_model)};
    res.reconstruction_forced = true;
  }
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
  const bool planar = p.spec.structure == Structure::kCoupled3;
  const std::vector<std::array<double, 9>> rotations = CurrentRotations(log, planar);
  if (res.current != "none") p.current_rotation = rotations;
  if (res.current == "given" && log.yaw.size() != n)
    res.warnings.push_back("--current " + options.current +
                           ": the log has no yaw column, so the current's direction is taken relative to the "
                           "heading at the start of each segment (integrated from the rates)");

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
  if (estimate.current && p.spec.structure == Structure::kFossen6 && !free[HydroIndex(1, 2)]) {
    free[kCurrentN + 2] = false;
    note[kCurrentN + 2] = "not identifiable: no excitation in w; kept at 0";
  }
  // Integrated and fitted: the excited DOFs (the others keep their logged
  // values), and roll and pitch when the structure integrates them and p or q moves.
  for (int i = 0; i < 6; ++i) p.modelled[i] = p.spec.dofs[i] && free[HydroIndex(1, i)];
  p.modelled[6] = p.modelled[7] = p.spec.integrate_attitude && (p.modelled[3] || p.modelled[4]);

  // Groups: decoupled DOFs are independent (p and q share the attitude; a
  // current couples u and v), the coupled structures are one group.
  std::vector<std::array<bool, 8>> group_modelled;
  if (p.spec.structure == Structure::kDecoupled && !estimate.current) {
    for (int i : {0, 1, 2, 5})
      if (p.modelled[i]) {
        std::array<bool, 8> g{};
        g[i] = true;
        group_modelled.push_back(g);
      }
    if (p.modelled[3] || p.modelled[4]) {
      std::array<bool, 8> g{};
      for (int i : {3, 4, 6, 7}) g[i] = p.modelled[i];
      group_modelled.push_back(g);
    }
  } else {
    group_modelled.push_back(p.modelled);
  }
  for (int i = 0; i < 8; ++i)
    if (p.modelled[i]) p.channels.push_back(i);
  for (int i = 0; i < kNumTheta; ++i)
    if (free[i]) p.free.push_back(i);

  // 2.-5. Equation error, output error, reconstruction and error model per group.
  std::vector<Group> groups(group_modelled.size());
  Theta theta = base;
  res.converged = true;
  for (size_t g = 0; g < groups.size(); ++g) {
    Group& G = groups[g];
    G.p = p;
    G.p.modelled = group_modelled[g];
    G.p.channels.clear();
    for (int i = 0; i < 8; ++i)
      if (G.p.modelled[i]) G.p.channels.push_back(i);
    G.p.free.clear();
    for (int i : p.free) {
      const bool hydro = i < 18;
      if (!hydro || G.p.modelled[i % 6]) G.p.free.push_back(i);
    }
    G.order = order;
    for (InputReconstruction r : order) G.tables.emplace_back(log, r, p.max_step);
    std::vector<const InputTable*> cand;
    for (const InputTable& t : G.tables) cand.push_back(&t);
    G.ee = EquationErrorEstimate(G.p, base, options.smoothing);
    res.ee_iterations += G.ee.iterations;
    G.oe = OutputErrorFit(&G.p, G.ee.theta, oe, cand);
    res.oe_iterations += G.oe.iterations;
    res.windows = std::max(res.windows, G.oe.windows);
    res.converged &= G.oe.converged;
    res.residual_variance = std::max(res.residual_variance, G.oe.residual_variance);
    for (int i : G.p.free) theta[i] = G.oe.theta[i];
    if (res.solver_report.empty() || !G.oe.converged) res.solver_report = G.oe.solver_report;
    bool finite = !G.oe.failed;
    for (int i : G.p.free) finite &= std::isfinite(G.oe.theta[i]);
    if (!finite)
      throw DivergedError("fathom identify: the " + std::string(StructureName(p.spec.structure)) +
                          " fit diverged (" + G.oe.solver_report +
                          "); no model written. Check the log's units and columns, try --structure coupled3 or a "
                          "shorter --window");
  }
  if (!res.converged) res.warnings.push_back("Ceres stopped before convergence: " + res.solver_report);
  {
    std::vector<std::string> names;
    for (const Group& G : groups) {
      std::string nm = ReconstructionName(G.order[G.oe.reconstruction]);
      if (groups.size() > 1) {
        std::string dofs;
        for (int c : G.p.channels)
          if (c < 6) dofs += std::string(dofs.empty() ? "" : "+") + kStateNames[c];
        nm = dofs + ": " + nm;
      }
      names.push_back(nm);
    }
    bool same = true;
    for (const Group& G : groups) same &= G.oe.reconstruction == groups[0].oe.reconstruction;
    res.reconstruction = same ? ReconstructionName(groups[0].order[groups[0].oe.reconstruction]) : Names(names);
  }

  // Parameters, uncertainty, identifiability.
  const auto& info = Parameters();
  const size_t nf = p.free.size();
  std::vector<int> pos(kNumTheta, -1);
  for (size_t k = 0; k < nf; ++k) pos[p.free[k]] = static_cast<int>(k);
  Eigen::MatrixXd cov = Eigen::MatrixXd::Constant(nf, nf, 0.0);
  std::vector<bool> have_cov(nf, false), pinned(nf, false);
  std::vector<double> quantile(nf, 1.96), inflation(nf, NAN), numerical(nf, NAN);
  res.covariance_ok = true;
  res.interval_quantile = 1.96;
  for (const Group& G : groups) {
    const ThetaCovariance& C = G.oe.cov;
    res.covariance_widened |= C.widened;
    res.clusters = std::max(res.clusters, C.clusters);
    if (C.widened) res.interval_quantile = std::max(res.interval_quantile, C.quantile);
    for (size_t a = 0; a < G.p.free.size(); ++a) {
      const int ka = pos[G.p.free[a]];
      pinned[ka] = G.oe.pinned[a];
      quantile[ka] = C.widened ? C.quantile : 1.96;
      if (!C.ok || pinned[ka]) continue;
      have_cov[ka] = true;
      inflation[ka] = C.inflation[a];
      numerical[ka] = C.numerical[a];
      for (size_t b = 0; b < G.p.free.size(); ++b) cov(ka, pos[G.p.free[b]]) = C.used(a, b);
    }
    bool any = false;
    for (size_t a = 0; a < G.p.free.size(); ++a) any |= !G.oe.pinned[a];
    if (!C.ok && any) res.covariance_ok = false;
  }
  res.correlation = Eigen::MatrixXd::Identity(nf, nf);
  for (size_t a = 0; a < nf; ++a)
    for (size_t b = 0; b < nf; ++b)
      if (a != b) {
        const double r = have_cov[a] && have_cov[b] ? cov(a, b) / std::sqrt(cov(a, a) * cov(b, b)) : NAN;
        res.correlation(a, b) = std::isfinite(r) ? r : 0.0;
      }
  bool all_white = true;
  for (const Group& G : groups)
    for (const Whiteness& w : G.oe.whiteness) all_white &= w.white;
  std::vector<std::string> not_identifiable, poorly, at_bound, correlated;
  for (int i = 0; i < kNumTheta; ++i) {
    if (!p.spec.free[i]) continue;
    ParamResult r;
    r.index = i;
    r.name = info[i].name;
    r.gz = info[i].gz;
    r.unit = info[i].unit;
    r.prior = prior.theta[i];
    r.free = free[i];
    r.value = free[i] ? theta[i] : base[i];
    r.initial = r.value;
    for (const Group& G : groups)
      for (int j : G.p.free)
        if (j == i) r.initial = G.ee.theta[i];
    r.note = note[i];
    const int k = pos[i];
    if (!free[i]) {
      r.identifiable = false;
    } else if (pinned[k]) {
      double lo, hi;
      ParameterBounds(prior, i, &lo, &hi);
      r.pinned = true;
      r.identifiable = false;
      r.note = "not identifiable: at its bound " + Fmt(r.value, 6) + " " + r.unit +
               " (the data push it past the physical range); no interval";
      at_bound.push_back(r.name);
    } else if (!have_cov[k]) {
      r.identifiable = false;
      r.note = "not identifiable: the information matrix is singular for this excitation";
      not_identifiable.push_back(r.name);
    } else {
      r.std_error = std::sqrt(std::max(0.0, cov(k, k)));
      r.inflation = inflation[k];
      r.numerical = numerical[k];
      r.lo = r.value - quantile[k] * r.std_error;
      r.hi = r.value + quantile[k] * r.std_error;
      const double scale = std::fabs(r.value);
      const double rel = scale > 0 ? r.std_error / scale : INFINITY;
      std::string corr_with;
      double worst = 0.0;
      for (size_t b = 0; b < nf; ++b) {
        if (static_cast<int>(b) == k || !have_cov[b]) continue;
        const double c = res.correlation(k, b);
        if (std::fabs(c) > 0.95) {
          corr_with += std::string(corr_with.empty() ? "" : ", ") + info[p.free[b]].name + " (" + Fmt(c, 3) + ")";
          if (p.free[b] > i) correlated.push_back(r.name + "/" + info[p.free[b]].name + " " + Fmt(c, 3));
        }
        worst = std::max(worst, std::fabs(c));
      }
      const bool credible = all_white || res.covariance_widened;
      r.well_determined = rel <= 0.05 && credible && worst < 0.99;
      if (!(rel <= 0.5)) {
        r.identifiable = false;
        r.note = std::isfinite(rel) ? "not identifiable from this excitation: relative standard error " +
                                          Fmt(100.0 * rel, 2) + " %"
                                    : "not identifiable from this excitation: estimate 0 with standard error " +
                                          Fmt(r.std_error, 3) + " " + r.unit;
        not_identifiable.push_back(r.name);
      } else if (rel > 0.05) {
        r.note = "poorly determined by this excitation: relative standard error " + Fmt(100.0 * rel, 2) + " %";
        poorly.push_back(r.name);
      } else if (worst >= 0.99) {
        r.note = "not well determined: correlated beyond 0.99, the linearised interval is not reliable";
        poorly.push_back(r.name);
      }
      if (!corr_with.empty()) r.note += std::string(r.note.empty() ? "" : "; ") + "correlation with " + corr_with;
    }
    if (r.free) res.free.push_back(static_cast<int>(res.params.size()));
    res.params.push_back(r);
  }
  if (!at_bound.empty())
    res.warnings.push_back("at a physical bound (no interval, kept out of the covariance): " + Names(at_bound));
  if (!not_identifiable.empty())
    res.warnings.push_back("not identifiable from this excitation: " + Names(not_identifiable));
  if (!poorly.empty()) res.warnings.push_back("poorly determined: " + Names(poorly));
  if (!correlated.empty())
    res.warnings.push_back("strongly correlated estimates (|r| > 0.95): " + Names(correlated));

  // 6. Validation by window simulation from the logged state, per group; and
  // the final model replayed with every reconstruction.
  res.t = log.t;
  res.measured = log.x;
  res.simulated.assign(n, {});
  for (auto& row : res.simulated) row.fill(NAN);
  std::vector<std::array<double, 8>> sim;
  std::array<double, 8> ss_fit{}, ss_hold{};
  for (InputReconstruction r : kAllReconstructions) {
    ReconstructionCheck chk;
    chk.name = ReconstructionName(r);
    chk.rmse_fit.fill(NAN);
    chk.rmse_holdout.fill(NAN);
    res.reconstructions.push_back(chk);
  }
  bool diverged = false;
  std::vector<double> window_starts;
  std::vector<Window> vwin[2];
  for (int part = 0; part < 2; ++part) {
    const size_t from = part == 0 ? 0 : p.fit_end, to = part == 0 ? p.fit_end : n;
    if (to > from) vwin[part] = MakeWindows(log, from, to, oe.window);
  }
  for (Group& G : groups) {
    const InputTable* chosen = G.p.input;
    std::vector<std::array<double, 8>> vx0[2];
    for (int part = 0; part < 2; ++part) vx0[part] = FitWindowStates(G.p, theta, vwin[part]);
    for (int ri = 0; ri < 3; ++ri) {
      const InputReconstruction r = kAllReconstructions[ri];
      InputTable own;
      const InputTable* table = nullptr;
      for (size_t c = 0; c < G.order.size(); ++c)
        if (G.order[c] == r) {
          table = &G.tables[c];
          const double cost = G.oe.candidate_cost[c];
          double& total = res.reconstructions[ri].cost;
          total = std::isfinite(total) ? total + cost : cost;
          if (static_cast<int>(c) == G.oe.reconstruction) res.reconstructions[ri].chosen = true;
        }
      if (!table) {
        own = InputTable(log, r, p.max_step);
        table = &own;
      }
      const bool is_chosen = table == chosen;
      G.p.input = table;
      std::array<double, 8> s_fit{}, s_hold{};
      for (int part = 0; part < 2; ++part) {
        for (size_t wi = 0; wi < vwin[part].size(); ++wi) {
          const Window& w = vwin[part][wi];
          SimulateWindow(G.p, theta, w, vx0[part][wi], &sim);
          if (is_chosen && &G == &groups[0]) window_starts.push_back(log.t[w.begin]);
          for (size_t k = w.begin; k < w.end; ++k) {
            for (int c : G.p.channels) {
              const double e = sim[k - w.begin][c] - log.x[k][c];
              (part == 0 ? s_fit : s_hold)[c] += e * e;
              if (is_chosen) {
                res.simulated[k][c] = sim[k - w.begin][c];
                if (!std::isfinite(e)) diverged = true;
              }
            }
          }
        }
      }
      for (int c : G.p.channels) {
        res.reconstructions[ri].rmse_fit[c] = std::sqrt(s_fit[c] / static_cast<double>(p.fit_end));
        if (p.fit_end < n)
          res.reconstructions[ri].rmse_holdout[c] = std::sqrt(s_hold[c] / static_cast<double>(n - p.fit_end));
        if (is_chosen) ss_fit[c] = s_fit[c], ss_hold[c] = s_hold[c];
      }
    }
    G.p.input = chosen;
  }
  res.window_starts = window_starts;
  if (diverged)
    throw DivergedError("fathom identify: the identified " + std::string(StructureName(p.spec.structure)) +
                        " model diverges when simulated over the log; no model written. The structure does not "
                        "describe this vehicle's motion (try another --structure, or check the log's units)");
  for (auto& chk : res.reconstructions)
    for (int c = 0; c < 8; ++c)
      if (!std::isfinite(chk.rmse_fit[c])) chk.rmse_fit[c] = 0.0, chk.rmse_holdout[c] = 0.0;

  res.adequate = true;
  std::string bad;
  std::vector<std::string> correlated_channels;
  for (const Group& G : groups) {
    for (size_t ci = 0; ci < G.p.channels.size(); ++ci) {
      const int c = G.p.channels[ci];
      ChannelFit f;
      f.entry = c;
      f.name = kStateNames[c];
      f.noise = noise[c];
      f.reconstruction = ReconstructionName(G.order[G.oe.reconstruction]);
      if (ci < G.oe.whiteness.size()) f.whiteness = G.oe.whiteness[ci];
      if (!f.whiteness.white) correlated_channels.push_back(f.name);
      const Moments mf = ChannelMoments(log, c, 0, p.fit_end);
      f.rms = mf.rms;
      f.std_fit = mf.std;
      f.rmse_fit = std::sqrt(ss_fit[c] / static_cast<double>(p.fit_end));
      f.nrmse_fit = mf.std > 0 ? f.rmse_fit / mf.std : 0.0;
      f.model_error = std::sqrt(std::max(0.0, f.rmse_fit * f.rmse_fit - f.noise * f.noise));
      double rmse = f.rmse_fit, sd = mf.std;
      if (p.fit_end < n) {
        const Moments mh = ChannelMoments(log, c, p.fit_end, n);
        sd = mh.std;
        f.rmse_holdout = std::sqrt(ss_hold[c] / static_cast<double>(n - p.fit_end));
        f.nrmse_holdout = mh.std > 0 ? f.rmse_holdout / mh.std : 0.0;
        rmse = f.rmse_holdout;
        if (!(mh.std > 5.0 * f.noise))
          res.warnings.push_back("the held-out tail barely moves in " + f.name + " (std " + Fmt(mh.std) + " " +
                                 kStateUnits[c] + ", noise " + Fmt(f.noise) +
                                 "): its NRMSE says little; end the log with excitation or choose --holdout");
      }
      const double explained = 1.5 * std::sqrt(f.noise * f.noise + f.model_error * f.model_error) + 1e-12;
      // Or negligible: below 1 % of the held-out signal (a noise-free log
      // whose remaining error is numerical).
      const bool held_ok = rmse <= explained || rmse <= 0.01 * sd;
      const bool small_error = f.model_error <= 0.05 * mf.std;
      f.adequate = held_ok && small_error;
      if (!f.adequate) {
        res.adequate = false;
        bad += std::string(bad.empty() ? "" : ", ") + f.name + " (" +
               (held_ok ? "model error " + Fmt(f.model_error) + " " + kStateUnits[c] + " = " +
                              Fmt(100.0 * f.model_error / std::max(mf.std, 1e-300), 2) + " % of its std"
                        : "held-out RMSE " + Fmt(rmse) + " " + kStateUnits[c] + " against noise " + Fmt(f.noise) +
                              " and model error " + Fmt(f.model_error)) +
               ")";
      }
      res.channels.push_back(f);
    }
  }

  // 7. A current the structure cannot explain: when still water does not
  // explain the log, the same identification with a constant current fitted
  // (same reconstruction); a current is suspected when it removes most of the
  // model error of u and v.
  if (res.current == "none" && !res.adequate && !options.no_current_check &&
      p.spec.structure != Structure::kDecoupled) {  // decoupled: the coupling is the likelier cause
    IdentifyOptions with = options;
    with.current = "fit";
    with.input_model = ReconstructionName(groups[0].order[groups[0].oe.reconstruction]);
    with.no_current_check = true;
    with.oe.progress = nullptr;
    try {
      const IdentifyResult alt = Identify(log, prior, with);
      double before = 0.0, after = 0.0;
      for (const ChannelFit& f : res.channels)
        if (f.entry < 3) before += f.model_error * f.model_error;
      for (const ChannelFit& f : alt.channels)
        if (f.entry < 3) after += f.model_error * f.model_error;
      std::array<double, 3> vc{};
      for (const ParamResult& q : alt.params)
        if (q.index >= kCurrentN) vc[q.index - kCurrentN] = q.value;
      const double speed = std::sqrt(vc[0] * vc[0] + vc[1] * vc[1] + vc[2] * vc[2]);
      if (after < 0.25 * before && speed > 0.01) {
        res.current_suspected = true;
        res.current_detected = vc;
        res.warnings.push_back(
            "a constant current of (" + Fmt(vc[0], 2) + ", " + Fmt(vc[1], 2) + (planar ? "" : ", " + Fmt(vc[2], 2)) +
            ") m/s NED" + (log.yaw.size() == n ? "" : " (relative to the initial heading: the log has no yaw)") +
            " explains the data: with it the model error of u, v falls from " + Fmt(std::sqrt(before), 3) + " to " +
            Fmt(std::sqrt(after), 3) + " m/s. A steady offset this still-water fit cannot explain: rerun with "
            "--current fit (or --current N,E if you know it)");
      }
    } catch (const std::exception&) {
      // The check is a hint: a failed refit leaves the verdict as it is.
    }
  }

  if (res.adequate) {
    double worst = 0.0;
    std::string worst_name;
    for (const ChannelFit& f : res.channels)
      if (f.std_fit > 0 && f.model_error / f.std_fit >= worst) worst = f.model_error / f.std_fit, worst_name = f.name;
    res.verdict = "adequate: on the held-out data the error of every channel is explained by its measurement "
                  "noise and the model error reported for it (largest model error: " +
                  Fmt(100.0 * worst, 2) + " % of the signal, in " + worst_name + ")";
  } else {
    res.verdict = std::string("INADEQUATE: the ") + StructureName(p.spec.structure) + " structure does not explain " +
                  bad +
                  (res.current_suspected ? "; the residuals look like a current (see the warning): try --current fit"
                   : p.spec.structure == Structure::kDecoupled ? " (coupled motion? try --structure coupled3 or fossen6)"
                   : p.spec.structure == Structure::kCoupled3 && (log.attitude_logged || p.noise[2] > 0)
                       ? " (heave/roll/pitch motion, a current, or thruster dynamics? try --structure fossen6 or "
                         "--current fit)"
                       : " (a current, thruster dynamics or off-diagonal terms? try --current fit)");
  }
  if (!correlated_channels.empty())
    res.warnings.push_back(std::string("the residuals of ") + Names(correlated_channels) +
                           " are correlated in time (Ljung-Box p < 0.01): model error, not white noise. " +
                           (res.covariance_widened ? "The covariance is the window sandwich (HAC) estimate over " +
                                                         std::to_string(res.clusters) + " windows, intervals " +
                                                         "+-" + Fmt(res.interval_quantile, 3) + " sigma (t)"
                                                   : std::string("")));
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

}  // namespace fathom::sysid

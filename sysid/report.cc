#include "sysid/report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sim/atomic_file.h"

namespace fathom::sysid {
namespace {

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string G(double v, int prec = 4) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", prec, v);
  return buf;
}


}  // namespace

void WriteIdentifiedJson(const std::string& path, const IdentifyResult& r, const ReportContext& c) {
  nlohmann::ordered_json j;
  j["fathom_identify"] = 1;
  j["log"] = c.log_path;
  j["model"] = c.model_path;
  j["model_out"] = c.urdf_out;
  j["structure"] = StructureName(r.spec.structure);
  nlohmann::json dofs = nlohmann::json::array();
  for (int i = 0; i < 6; ++i)
    if (r.spec.dofs[i]) dofs.push_back(kStateNames[i]);
  j["dofs"] = dofs;
  j["input"] = c.log->input;
  j["samples"] = {{"rows", c.log->rows},           {"used", c.log->t.size()},
                  {"fitted", r.fit_samples},       {"held_out", r.holdout_samples},
                  {"skipped_nan", c.log->skipped_nan}, {"skipped_time", c.log->skipped_time},
                  {"skipped_truncated", c.log->skipped_truncated}, {"gaps", c.log->gaps},
                  {"median_dt", c.log->median_dt}};
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  for (const ParamResult& p : r.params) {
    nlohmann::ordered_json e;
    e["value"] = p.value;
    e["std_error"] = Num(p.std_error);
    e["ci95"] = {Num(p.lo), Num(p.hi)};
    e["initial"] = p.initial;
    e["prior"] = p.prior;
    e["unit"] = p.unit;
    if (!p.gz.empty()) e["gz"] = p.gz;
    e["estimated"] = p.free;
    e["identifiable"] = p.identifiable;
    e["well_determined"] = p.well_determined;
    e["at_bound"] = p.pinned;
    e["std_error_inflation"] = Num(p.inflation);
    e["numerical_error"] = Num(p.numerical);
    if (!p.note.empty()) e["note"] = p.note;
    params[p.name] = e;
  }
  j["parameters"] = params;
  nlohmann::ordered_json corr;
  nlohmann::json names = nlohmann::json::array();
  for (int k : r.free) names.push_back(r.params[k].name);
  corr["parameters"] = names;
  nlohmann::json m = nlohmann::json::array();
  for (Eigen::Index a = 0; a < r.correlation.rows(); ++a) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index b = 0; b < r.correlation.cols(); ++b) row.push_back(Num(r.correlation(a, b)));
    m.push_back(row);
  }
  corr["matrix"] = m;
  corr["available"] = r.covariance_ok;
  j["correlation"] = corr;
  nlohmann::ordered_json fit = nlohmann::ordered_json::object();
  for (const ChannelFit& f : r.channels)
    fit[f.name] = {{"nrmse_holdout", Num(f.nrmse_holdout)}, {"rmse_holdout", Num(f.rmse_holdout)},
                   {"nrmse_fit", Num(f.nrmse_fit)},         {"rmse_fit", Num(f.rmse_fit)},
                   {"noise_sigma", Num(f.noise)},           {"model_error", Num(f.model_error)},
                   {"input_reconstruction", f.reconstruction},
                   {"ljung_box", {{"q", Num(f.whiteness.q)}, {"p", Num(f.whiteness.p)}, {"lags", f.whiteness.lags},
                                  {"rho1", Num(f.whiteness.rho1)}, {"white", f.whiteness.white}}},
                   {"adequate", f.adequate}};
  j["fit"] = fit;
  nlohmann::ordered_json recon;
  recon["chosen"] = r.reconstruction;
  recon["forced"] = r.reconstruction_forced;
  nlohmann::ordered_json replay = nlohmann::ordered_json::object();
  for (const ReconstructionCheck& k : r.reconstructions) {
    nlohmann::ordered_json e;
    e["pass1_cost"] = Num(k.cost);
    e["chosen"] = k.chosen;
    nlohmann::ordered_json fit_rmse = nlohmann::ordered_json::object(), hold_rmse = nlohmann::ordered_json::object();
    for (const ChannelFit& f : r.channels) {
      fit_rmse[f.name] = Num(k.rmse_fit[f.entry]);
      hold_rmse[f.name] = Num(k.rmse_holdout[f.entry]);
    }
    e["rmse_fit"] = fit_rmse;
    e["rmse_holdout"] = hold_rmse;
    replay[k.name] = e;
  }
  recon["replay"] = replay;
  j["input_reconstruction"] = recon;
  j["error_model"] = {{"covariance", r.covariance_widened ? "window_hac_sandwich" : "classic"},
                      {"windows", r.clusters},
                      {"interval_quantile", r.interval_quantile}};
  j["current"] = {{"model", r.current},
                  {"suspected", r.current_suspected},
                  {"detected_ned", {r.current_detected[0], r.current_detected[1], r.current_detected[2]}}};
  j["adequate"] = r.adequate;
  j["verdict"] = r.verdict;
  j["solver"] = {{"equation_error_iterations", r.ee_iterations},
                 {"output_error_iterations", r.oe_iterations},
                 {"windows", r.windows},
                 {"window_seconds", c.options.oe.window},
                 {"loss", c.options.oe.loss},
                 {"converged", r.converged},
                 {"residual_variance", r.residual_variance},
                 {"seconds", r.seconds},
                 {"report", r.solver_report}};
  j["warnings"] = r.warnings;
  WriteFileAtomically(path, j.dump(2) + "\n");
}

void WriteReportMarkdown(const std::string& path, const IdentifyResult& r, const ReportContext& c) {
  std::ostringstream md;
  md << "# System identification: " << StructureName(r.spec.structure) << "\n\n";
  md << "- log: `" << c.log_path << "` (" << c.log->t.size() << " of " << c.log->rows << " rows used";
  if (c.log->skipped_nan) md << "; " << c.log->skipped_nan << " skipped for NaN/empty values";
  if (c.log->skipped_time) md << "; " << c.log->skipped_time << " skipped, time not increasing";
  if (c.log->skipped_truncated) md << "; " << c.log->skipped_truncated << " truncated row skipped";
  if (c.log->gaps) md << "; " << c.log->gaps << " gaps, fitted as separate segments";
  md << "; median step " << G(c.log->median_dt) << " s)\n";
  md << "- input: " << c.log->input << "; columns: t=`" << c.log->columns.at("t") << "`";
  for (const ChannelFit& f : r.channels)
    if (auto it = c.log->columns.find(f.name); it != c.log->columns.end()) md << " " << f.name << "=`" << it->second << "`";
  md << "\n- model: `" << c.model_path << "` -> `" << c.urdf_out << "`\n";
  md << "- fitted: the first " << r.fit_samples << " samples; held out: the last " << r.holdout_samples;
  if (std::isfinite(r.holdout_t0)) md << " (t >= " << G(r.holdout_t0) << " s)";
  md << "\n- solver: equation error " << r.ee_iterations << " iterations, output error (multiple shooting, "
     << r.windows << " windows of " << G(c.options.oe.window) << " s, " << c.options.oe.loss << " loss) "
     << r.oe_iterations << " iterations, " << (r.converged ? "converged" : "NOT converged") << ", " << G(r.seconds, 3)
     << " s\n\n";
  md << "- input reconstruction: **" << r.reconstruction << "** ("
     << (r.reconstruction_forced ? "forced with --input-model" : "chosen from the data: lowest pass-1 cost") << ")\n";
  md << "- error model: " << (r.covariance_widened ? "residuals correlated in time, so the covariance is the window "
                                                     "sandwich (HAC) over " + std::to_string(r.clusters) +
                                                     " windows and the intervals are +-" + G(r.interval_quantile, 3) +
                                                     " sigma (Student t)"
                                                   : std::string("residuals white (Ljung-Box), classic covariance"))
     << "\n- current: " << r.current << "\n\n";
  md << "**Verdict: " << r.verdict << "**\n\n";
  for (const std::string& w : r.warnings) md << "> warning: " << w << "\n\n";

  md << "## Parameters\n\nstd error: the statistical standard error and the simulation's own step error "
        "(RK4 at --max-step, Richardson: every window simulated again with the step halved) in quadrature; "
        "the step error is also given on its own.\n\n"
        "| parameter | value | std error | of it: step error | 95 % interval | initial (equation error) | model file | unit | |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  // (std error "–": none, e.g. at a bound)
  for (const ParamResult& p : r.params) {
    md << "| " << p.name << (p.gz.empty() ? "" : " (" + p.gz + ")") << " | " << G(p.value, 6) << " | "
       << G(p.std_error, 3) << " | " << G(p.numerical, 2) << " | " << (std::isfinite(p.lo) ? "[" + G(p.lo, 5) + ", " + G(p.hi, 5) + "]" : "–")
       << " | " << G(p.initial, 5) << " | " << G(p.prior, 5) << " | " << p.unit << " | "
       << (!p.free ? "held: " + p.note : p.identifiable ? p.note : "**" + p.note + "**") << " |\n";
  }
  md << "\n## Fit per channel\n\nWindow simulations from the logged state at each window start; "
        "NRMSE = RMSE / std(measured); model error = sqrt(RMSE fitted^2 - noise^2). Adequate: held-out RMSE <= "
        "1.5 sqrt(noise^2 + model error^2) (or below 1 % of the held-out std) and model error <= 5 % of the std. Ljung-Box over 20 lags.\n\n"
        "| channel | NRMSE held out | NRMSE fitted | RMSE held out | noise sigma | model error | Ljung-Box p | "
        "lag-1 autocorrelation | adequate |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const ChannelFit& f : r.channels)
    md << "| " << f.name << " | " << G(100 * f.nrmse_holdout, 3) << " % | " << G(100 * f.nrmse_fit, 3) << " % | "
       << G(f.rmse_holdout, 3) << " | " << G(f.noise, 3) << " | " << G(f.model_error, 3) << " | "
       << G(f.whiteness.p, 3) << (f.whiteness.white ? "" : " (correlated)") << " | " << G(f.whiteness.rho1, 3)
       << " | " << (f.adequate ? "yes" : "**no**") << " |\n";
  md << "\n## Input reconstruction\n\nThe final model replayed with each reconstruction of the wrench between "
        "samples (window simulations, RMSE per channel; pass-1 cost: the first pass's cost with that reconstruction on the comparison windows, its minimum linearised at the first pass's estimate).\n\n"
        "| reconstruction | pass-1 cost |";
  for (const ChannelFit& f : r.channels) md << " RMSE " << f.name << " fitted | RMSE " << f.name << " held out |";
  md << "\n|---|---|";
  for (size_t k = 0; k < r.channels.size(); ++k) md << "---|---|";
  md << "\n";
  for (const ReconstructionCheck& k : r.reconstructions) {
    md << "| " << (k.chosen ? "**" + k.name + "** (chosen)" : k.name) << " | " << G(k.cost, 5) << " |";
    for (const ChannelFit& f : r.channels) md << " " << G(k.rmse_fit[f.entry], 3) << " | " << G(k.rmse_holdout[f.entry], 3) << " |";
    md << "\n";
  }
  if (r.covariance_ok && r.correlation.rows() > 1) {
    md << "\n## Correlation of the estimates\n\n|";
    for (int k : r.free) md << " | " << r.params[k].name;
    md << " |\n|---";
    for (size_t k = 0; k < r.free.size(); ++k) md << "|---";
    md << "|\n";
    for (size_t a = 0; a < r.free.size(); ++a) {
      md << "| " << r.params[r.free[a]].name;
      for (size_t b = 0; b < r.free.size(); ++b) {
        const double v = r.correlation(a, b);
        md << " | " << (a != b && std::fabs(v) > 0.9 ? "**" + G(v, 3) + "**" : G(v, 2));
      }
      md << " |\n";
    }
  }
  if (!c.plots.empty()) {
    md << "\n## Measured and simulated\n\n";
    for (const std::string& p : c.plots) md << "![" << p << "](" << p << ")\n\n";
  }
  md << "\nCommand: `" << c.command << "`\n";
  WriteFileAtomically(path, md.str());
}

}  // namespace fathom::sysid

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
                   {"noise_sigma", Num(f.noise)},           {"adequate", f.adequate}};
  j["fit"] = fit;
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
  md << "**Verdict: " << r.verdict << "**\n\n";
  for (const std::string& w : r.warnings) md << "> warning: " << w << "\n\n";

  md << "## Parameters\n\n| parameter | value | std error | 95 % interval | initial (equation error) | model file | unit | |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const ParamResult& p : r.params) {
    md << "| " << p.name << (p.gz.empty() ? "" : " (" + p.gz + ")") << " | " << G(p.value, 6) << " | "
       << G(p.std_error, 3) << " | " << (std::isfinite(p.lo) ? "[" + G(p.lo, 5) + ", " + G(p.hi, 5) + "]" : "–")
       << " | " << G(p.initial, 5) << " | " << G(p.prior, 5) << " | " << p.unit << " | "
       << (!p.free ? "held: " + p.note : p.identifiable ? p.note : "**" + p.note + "**") << " |\n";
  }
  md << "\n## Fit per channel\n\nWindow simulations from the logged state at each window start; "
        "NRMSE = RMSE / std(measured). Adequate: held-out RMSE <= 2 noise + 2 % std.\n\n"
        "| channel | NRMSE held out | NRMSE fitted | RMSE held out | noise sigma | adequate |\n|---|---|---|---|---|---|\n";
  for (const ChannelFit& f : r.channels)
    md << "| " << f.name << " | " << G(100 * f.nrmse_holdout, 3) << " % | " << G(100 * f.nrmse_fit, 3) << " % | "
       << G(f.rmse_holdout, 3) << " | " << G(f.noise, 3) << " | " << (f.adequate ? "yes" : "**no**") << " |\n";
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

// fathom identify LOG.csv --model MODEL.urdf [options]
//
// Identifies added mass and damping (and optionally a thrust gain, buoyancy and
// centre of buoyancy) from a log, and writes in --out: identified.json, a copy
// of the model with the values in its gz-sim Hydrodynamics block, report.md
// and PNG plots of measured and simulated velocities (docs/sysid.md).
#include <glog/logging.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/args.h"
#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/run_directory.h"
#include "render/plot.h"
#include "sim/error.h"
#include "sysid/identify.h"
#include "sysid/log_data.h"
#include "sysid/report.h"
#include "sysid/urdf_writeback.h"

namespace fathom {
namespace {

namespace fs = std::filesystem;
using namespace fathom::sysid;

const std::vector<OptionSpec> kOptions = {
    {"model", true, false, "the vehicle's URDF (rigid body, prior coefficients; the copy written back)"},
    {"structure", true, false, "decoupled, coupled3 (default; thesis eq. 3.16) or fossen6"},
    {"dofs", true, false, "fitted DOFs, e.g. u,v,r or all (decoupled only; coupled3 is u,v,r, fossen6 all)"},
    {"map", true, true, "NAME=COLUMN: the log's column for t, u..r, roll, pitch, tau_X..tau_N, thrust_i, rpm_i"},
    {"input", true, false, "auto (default), tau, thrust or rpm (per-thruster, converted with the model)"},
    {"input-model", true, false,
     "the wrench between samples: auto (default: chosen from the data), hold, linear or bandlimited"},
    {"hold", true, false, "the same as --input-model: zoh (= hold) or linear"},
    {"current", true, false, "none (default; a current is detected and reported), fit, or N,E[,D] m/s (NED)"},
    {"true-state", false, false, "use u, v, ... even when the log has a sensor's u_meas, ..."},
    {"estimate", true, false, "also estimate: thrust_gain, buoyancy, cob (comma list; fossen6 only)"},
    {"window", true, false, "multiple-shooting window, s (default 5)"},
    {"holdout", true, false, "fraction of the log held out at its end for validation (default 0.2)"},
    {"loss", true, false, "huber (default), cauchy or none"},
    {"loss-scale", true, false, "robust loss scale in noise sigmas (default 3)"},
    {"smoothing", true, false, "Savitzky-Golay window of the equation-error start, s (default 0.5)"},
    {"max-step", true, false, "RK4 sub-step of the window simulations, s (default 0.02)"},
    {"gravity", true, false, "m/s^2 (default 9.81)"},
    {"density", true, false, "water density, kg/m^3 (default 1000)"},
    {"threads", true, false, "Ceres threads (default 1: bit-reproducible)"},
    {"out", true, false, "output directory (default: identify_<structure> next to the log)"},
    {"force", false, false, "replace an earlier identify output directory"},
    {"no-plots", false, false, "skip the PNG plots"},
    {"quiet", false, false, "no progress line and no summary on stdout"},
    {"help", false, false, "this help"},
};

double Number(const ParsedArgs& a, const std::string& key, double def, double lo, double hi) {
  return a.Has(key) ? ParseOptionNumber(key, a.Get(key), lo, hi) : def;
}

void Plot(const std::string& path, const IdentifyResult& r, const std::string& title, double t_from) {
  render::PlotFigure fig;
  fig.title = title;
  fig.panel_height = 220;
  for (const ChannelFit& f : r.channels) {
    const int c = f.entry;
    render::PlotPanel panel;
    char buf[160];
    if (std::isfinite(f.nrmse_holdout))
      std::snprintf(buf, sizeof buf, "%s: NRMSE %.2f %% held out, %.2f %% fitted", kStateNames[c],
                    100 * f.nrmse_holdout, 100 * f.nrmse_fit);
    else
      std::snprintf(buf, sizeof buf, "%s: NRMSE %.2f %% fitted (no held-out tail)", kStateNames[c], 100 * f.nrmse_fit);
    panel.title = buf;
    panel.x_label = "t [s]";
    panel.y_label = std::string(kStateNames[c]) + " [" + kStateUnits[c] + "]";
    render::PlotSeries meas{"measured", {}, {}, 0x7f7f7f, false, 1.0};
    render::PlotSeries sim{"simulated (identified model)", {}, {}, 0xd62728, false, 1.5};
    for (size_t k = 0; k < r.t.size(); ++k) {
      if (r.t[k] < t_from) continue;
      meas.x.push_back(r.t[k]);
      meas.y.push_back(r.measured[k][c]);
      sim.x.push_back(r.t[k]);
      sim.y.push_back(r.simulated[k][c]);
    }
    panel.series = {meas, sim};
    if (std::isfinite(r.holdout_t0) && r.holdout_t0 > t_from) {
      panel.vlines = {r.holdout_t0};
      panel.vline_label = "held-out data from here";
    }
    fig.panels.push_back(panel);
  }
  render::WritePlotPng(path, fig);
}

}  // namespace

int IdentifyCommand(const std::vector<std::string>& args) {
  const ParsedArgs a = ParseArgs(args, kOptions);
  // Ceres logs through glog; what it would warn about (a rank-deficient
  // covariance) is in the report, so only its errors reach stderr.
  if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("fathom");
  FLAGS_minloglevel = google::GLOG_ERROR;
  if (a.Has("help")) {
    std::cout << "usage: fathom identify LOG.csv --model MODEL.urdf [options]\n\n" << OptionsHelp(kOptions)
              << "\nSee docs/sysid.md.\n";
    return kExitOk;
  }
  if (a.positionals.size() != 1) throw InputError("fathom identify: expected one LOG.csv (fathom identify --help)");
  if (!a.Has("model")) throw InputError("fathom identify: --model MODEL.urdf is required (the vehicle's URDF)");
  const std::string log_path = a.positionals[0];
  const std::string model = a.Get("model");
  if (log_path.empty()) throw InputError("fathom identify: the LOG.csv path is empty");
  if (model.empty()) throw InputError("fathom identify: --model: the path is empty: expected a URDF model file");
  if (a.Has("out") && a.Get("out").empty()) throw InputError("fathom identify: --out: the path is empty");

  IdentifyOptions opt;
  try {
    opt.structure = ParseStructure(a.Get("structure", "coupled3"));
    opt.dofs = a.Get("dofs");
    std::stringstream est(a.Get("estimate"));
    for (std::string tok; std::getline(est, tok, ',');) {
      if (tok == "thrust_gain") opt.estimate.thrust_gain = true;
      else if (tok == "buoyancy") opt.estimate.buoyancy = true;
      else if (tok == "cob") opt.estimate.cob = true;
      else throw std::invalid_argument("--estimate: '" + tok + "' is not thrust_gain, buoyancy or cob");
    }
    EstimateOptions with_current = opt.estimate;
    with_current.current = a.Get("current") == "fit";
    MakeProblemSpec(opt.structure, opt.dofs, with_current);  // validate early
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("fathom identify: ") + e.what());
  }
  opt.oe.window = Number(a, "window", 5.0, 0.05, 1e6);
  opt.holdout = Number(a, "holdout", 0.2, 0.0, 0.89);
  opt.oe.loss = a.Get("loss", "huber");
  if (opt.oe.loss != "huber" && opt.oe.loss != "cauchy" && opt.oe.loss != "none")
    throw InputError("--loss: expected huber, cauchy or none, got '" + opt.oe.loss + "'");
  opt.oe.loss_scale = Number(a, "loss-scale", 3.0, 0.1, 100.0);
  opt.smoothing = Number(a, "smoothing", 0.5, 0.0, 100.0);
  opt.max_step = Number(a, "max-step", 0.02, 1e-5, 1.0);
  if (a.Has("hold") && a.Has("input-model"))
    throw InputError("--hold and --input-model: give one of them (--hold is the older name)");
  opt.input_model = a.Has("hold") ? a.Get("hold") : a.Get("input-model", "auto");
  if (a.Has("hold") && opt.input_model != "zoh" && opt.input_model != "linear")
    throw InputError("--hold: expected zoh or linear, got '" + opt.input_model + "'");
  if (opt.input_model != "auto") {
    try {
      ParseReconstruction(opt.input_model);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--input-model: ") + e.what() + " (or auto)");
    }
  }
  opt.current = a.Get("current");
  opt.oe.threads = static_cast<int>(Number(a, "threads", 1, 1, 64));
  const double gravity = Number(a, "gravity", 9.81, 0.0, 100.0);
  const double density = Number(a, "density", 1000.0, 1.0, 1e5);
  const bool quiet = a.Has("quiet");
  const bool tty = !quiet && isatty(STDERR_FILENO);
  if (tty)
    opt.oe.progress = [](const std::string& s) { std::fprintf(stderr, "\r[identify] %-78s", s.c_str()); };

  LogOptions lo;
  for (const std::string& m : a.values.count("map") ? a.values.at("map") : std::vector<std::string>{}) {
    try {
      ParseColumnMapping(m, &lo.map);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("fathom identify: ") + e.what());
    }
  }
  const std::string input = a.Get("input", "auto");
  if (input == "auto") lo.input = LogInput::kAuto;
  else if (input == "tau") lo.input = LogInput::kTau;
  else if (input == "thrust") lo.input = LogInput::kThrust;
  else if (input == "rpm") lo.input = LogInput::kRpm;
  else throw InputError("--input: expected auto, tau, thrust or rpm, got '" + input + "'");
  lo.true_state = a.Has("true-state");
  lo.read_yaw = a.Has("current");
  lo.model_urdf = model;

  const ModelPrior prior = LoadModelPrior(model, gravity, density);
  const ProblemSpec spec = MakeProblemSpec(opt.structure, opt.dofs, opt.estimate);
  std::array<bool, 8> need_state{};
  for (int i = 0; i < 6; ++i) need_state[i] = spec.dofs[i];
  need_state[6] = need_state[7] = spec.integrate_attitude;
  std::array<bool, 6> need_tau = spec.dofs;
  const LogData log = LoadLog(log_path, lo, need_state, need_tau);

  fs::path out = a.Has("out") ? fs::path(a.Get("out"))
                              : fs::path(log_path).parent_path() / (std::string("identify_") + StructureName(opt.structure));
  // The inputs must survive a --force replacement of the output directory.
  {
    std::error_code ec;
    const fs::path out_abs = fs::weakly_canonical(fs::absolute(out, ec), ec);
    if (ec) throw InputError("--out " + out.string() + ": cannot use it: " + ec.message());
    for (const std::string& in : {log_path, model}) {
      const fs::path in_abs = fs::weakly_canonical(fs::absolute(in, ec), ec);
      const auto rel = in_abs.lexically_relative(out_abs);
      if (!rel.empty() && *rel.begin() != "..")
        throw InputError("--out " + out.string() + ": " + in +
                         " is inside it, and writing the results there would replace it; choose another --out");
    }
  }
  // Identify first, then touch the output directory: a failed fit clobbers nothing.
  IdentifyResult r;
  try {
    r = Identify(log, prior, opt);
  } catch (const DivergedError& e) {
    if (tty) std::fprintf(stderr, "\r%-90s\r", "");
    std::fprintf(stderr, "%s\n", e.what());
    return kExitDiverged;
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("fathom identify: ") + e.what());
  }
  if (tty) std::fprintf(stderr, "\r%-90s\r", "");
  RunDirectory dir(out, a.Has("force"), "identify", {log_path, model});
  const fs::path written_in = dir.path();  // out itself, or the sibling of a replacement

  ReportContext ctx;
  ctx.log_path = log_path;
  ctx.model_path = model;
  ctx.log = &log;
  ctx.options = opt;
  ctx.command = "fathom identify";
  for (const std::string& s : args) ctx.command += " " + s;
  const std::string urdf_name = fs::path(model).filename().string();
  const fs::path urdf_out = written_in / urdf_name;
  ctx.urdf_out = (out / urdf_name).string();
  dir.Register(urdf_name);
  WriteIdentifiedUrdf(model, urdf_out.string(), GzValues(r),
                      std::string(" Hydrodynamic coefficients identified by fathom identify (") +
                          StructureName(opt.structure) + ") from " + fs::path(log_path).filename().string() +
                          "; see identified.json next to this file. ");
  if (!a.Has("no-plots")) {
    dir.Register("fit.png");
    Plot((written_in / "fit.png").string(), r,
         std::string("fathom identify, ") + StructureName(opt.structure) + ": measured vs simulated", -1e300);
    ctx.plots.push_back("fit.png");
    if (std::isfinite(r.holdout_t0)) {
      dir.Register("fit_holdout.png");
      Plot((written_in / "fit_holdout.png").string(), r, "held-out tail (not used by the fit)", r.holdout_t0);
      ctx.plots.push_back("fit_holdout.png");
    }
  }
  dir.Register("identified.json");
  WriteIdentifiedJson((written_in / "identified.json").string(), r, ctx);
  dir.Register("report.md");
  WriteReportMarkdown((written_in / "report.md").string(), r, ctx);
  // Every file is written: only now does the result replace an earlier one.
  const std::string warning = dir.Commit();
  if (!warning.empty()) std::fprintf(stderr, "fathom: warning: %s\n", warning.c_str());

  if (!quiet) {
    std::printf("%-12s %14s %12s %30s %12s\n", "parameter", "value", "std error", "95 % interval", "model file");
    for (const ParamResult& p : r.params) {
      char ci[64] = "-", se[32] = "-";
      if (std::isfinite(p.lo)) std::snprintf(ci, sizeof ci, "[%.5g, %.5g]", p.lo, p.hi);
      if (std::isfinite(p.std_error)) std::snprintf(se, sizeof se, "%.3g", p.std_error);
      std::printf("%-12s %14.6g %12s %30s %12.5g %s\n", p.name.c_str(), p.value, se, ci, p.prior,
                  !p.free ? "(held)" : p.pinned ? "(at its bound)" : !p.identifiable ? "(not identifiable)"
                  : p.well_determined ? "" : "(poorly determined)");
    }
    for (const ChannelFit& f : r.channels) {
      char hold[32] = "-";
      if (std::isfinite(f.nrmse_holdout)) std::snprintf(hold, sizeof hold, "%6.2f %%", 100 * f.nrmse_holdout);
      std::printf("fit %-6s NRMSE held out %s, fitted %6.2f %%, model error %.3g, residuals %s%s\n", f.name.c_str(),
                  hold, 100 * f.nrmse_fit, f.model_error, f.whiteness.white ? "white" : "correlated",
                  f.adequate ? "" : "  <- inadequate");
    }
    std::printf("input reconstruction: %s (%s); covariance: %s\n", r.reconstruction.c_str(),
                r.reconstruction_forced ? "forced" : "chosen from the data",
                r.covariance_widened ? "window HAC sandwich (residuals correlated)" : "classic (residuals white)");
  }
  if (quiet) return kExitOk;
  for (const std::string& w : r.warnings) std::fprintf(stderr, "[identify] warning: %s\n", w.c_str());
  if (!r.adequate) std::fprintf(stderr, "[identify] WARNING: %s\n", r.verdict.c_str());
  std::fprintf(stderr, "[identify] %s: %d + %d Ceres iterations, %.2f s -> %s\n", StructureName(opt.structure),
               r.ee_iterations, r.oe_iterations, r.seconds, out.string().c_str());
  return kExitOk;
}

}  // namespace fathom

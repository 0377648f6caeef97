// The figures of `fathom plot`: what a run's log shows, as PNG files drawn
// with render/plot.h. One or more runs of the same vehicle are overlaid (one
// colour per run), so a controller can be compared with another.
//
// From a vehicle's log (the columns of `fathom run`'s <vehicle>.csv) it draws,
// each only when its columns are there:
//   <v>_top.png        top view: North (x) up, East (y) to the right, equal
//                      scale, the trajectory of each run and, dashed grey, the
//                      path its guidance plugin followed (path_ref_x, path_ref_y:
//                      the reference point on the path, logged by los, aguiar
//                      and romulo, so the trace goes as far as the run got), a
//                      dot at the start
//   <v>_states.png     the states that have a reference column (ref_<var>, or
//                      the guidance plugin's g_ref_<var>), and z, yaw, u, v, r
//                      when no reference exists: each against its reference
//                      (dashed). Angles and rates in degrees.
//   <v>_tau.png        the commanded body wrench tau_X ... tau_N, the
//                      components that are nonzero somewhere
//   <v>_thrusters.png  thrust_i (what the thrusters deliver), the allocator's
//                      commands f_i when logged, and the number of thrusters
//                      saturated (m_sat_count of the metrics plugin, else the
//                      sum of the allocator's sat_i); one figure per run
//                      (<v>_<run>_thrusters.png when several runs are drawn)
//   <v>_cte.png        the guidance's cross-track error (cte), m
// With `columns` set, only <v>_columns.png: one panel per listed column
// against t (angles are not converted: the column's own unit).
//
// Pure drawing: the tables are read by the caller (app/plot_command.cc).
// Errors: InputError for a listed column no run has (naming the columns
// there are), std::runtime_error if a file cannot be written.
#ifndef FATHOM_RENDER_RUN_PLOTS_H_
#define FATHOM_RENDER_RUN_PLOTS_H_

#include <string>
#include <vector>

namespace fathom::render {

// A log as columns of numbers (a field that is not a number is NaN).
struct LogTable {
  std::string run;   // label in legends and file names, e.g. the run folder's name
  std::string path;  // the CSV file, for messages
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // columns[i] holds names[i], one value per row
  // The column named `name`, nullptr if there is none.
  const std::vector<double>* Find(const std::string& name) const;
};

struct RunPlotOptions {
  std::vector<std::string> columns;  // empty: the default figures
  int width = 1200;
};

// Writes the figures above for `vehicle` into `out_dir` (which must exist);
// returns the files written, in order.
std::vector<std::string> WriteRunPlots(const std::vector<LogTable>& runs, const std::string& vehicle,
                                       const std::string& out_dir, const RunPlotOptions& options);

}  // namespace fathom::render

#endif  // FATHOM_RENDER_RUN_PLOTS_H_

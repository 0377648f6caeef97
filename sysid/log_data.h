// The log `fathom identify` fits: a CSV file with a header row, read into
// time, measured state and body wrench, with bad rows skipped and counted.
//
// Columns (fathom's own names; a user's log maps its names with --map):
//   t                       s, strictly increasing (rows that are not are skipped)
//   u v w p q r             body FRD velocities, m/s and rad/s
//   roll pitch              rad (needed when the structure integrates attitude)
//   tau_X ... tau_N         body FRD wrench, N and N m        (input "tau"), or
//   thrust_1 ... thrust_n   per-thruster thrust, N            (input "thrust"), or
//   rpm_1 ... rpm_n         per-thruster signed RPM           (input "rpm"),
//                           converted with the model's thrust curve and geometry
//                           (sysid/thruster_wrench.h).
// fathom logs with a state_sensor hold u_meas ...: those are used (what a real
// vehicle's navigation would give) unless `true_state`. "auto" input takes
// thrust_i when the log has them (what the thrusters delivered; tau_* in a closed
// loop is the controller's request), else tau_*.
//
// Rows with NaN/inf or empty fields in a used column are skipped; so is a
// truncated last row. A time step longer than 5x the median starts a new
// segment (the fit never integrates across a gap). Irregular sampling is kept as
// it is: the models integrate between the real time stamps.
// Errors (fathom::InputError, naming file, line and column): unreadable file,
// no header, a missing column (with the columns the log has), a field that is
// not a number, a row with the wrong number of fields (except the last).
#ifndef FATHOM_SYSID_LOG_DATA_H_
#define FATHOM_SYSID_LOG_DATA_H_

#include <array>
#include <map>
#include <string>
#include <vector>

namespace fathom::sysid {

enum class LogInput { kAuto, kTau, kThrust, kRpm };

struct LogOptions {
  std::map<std::string, std::string> map;  // fathom column name -> the log's column
  LogInput input = LogInput::kAuto;
  bool true_state = false;
  std::string model_urdf;                  // for thrust/rpm inputs
  bool read_yaw = false;                   // read the heading `yaw` (rad) when the log has it
};

struct LogData {
  std::string path;
  std::vector<double> t;
  std::vector<std::array<double, 8>> x;    // u v w p q r roll pitch
  std::vector<std::array<double, 6>> tau;  // X Y Z K M N
  std::vector<size_t> segment_begin;       // first sample of each segment (last ends at t.size())
  size_t rows = 0;                         // data rows in the file
  size_t skipped_nan = 0, skipped_time = 0, skipped_truncated = 0;
  size_t gaps = 0;
  double median_dt = 0.0;
  std::map<std::string, std::string> columns;  // fathom name -> column used
  std::string input;                           // "tau", "thrust (8 thrusters)", ...
  bool attitude_logged = false;                // roll and pitch came from the log (else 0)
  std::vector<double> yaw;                     // heading, rad (read_yaw and logged; else empty)
};

// needed_state: entries of [u v w p q r roll pitch] that must be in the log;
// needed_tau: wrench rows that are used. Others are read when present, else 0.
// The file is read as <fathom/input_file.h> says (a regular file of at most
// 256 MiB). Throws InputError with the path and line.
LogData LoadLog(const std::string& path, const LogOptions& options, const std::array<bool, 8>& needed_state,
                const std::array<bool, 6>& needed_tau);
// The same from the log's text, as if read from `path` (tests, the fuzzer).
LogData LoadLogText(const std::string& text, const std::string& path, const LogOptions& options,
                    const std::array<bool, 8>& needed_state, const std::array<bool, 6>& needed_tau);

// Parses "name=column" (throws std::invalid_argument naming the accepted names).
void ParseColumnMapping(const std::string& arg, std::map<std::string, std::string>* map);

}  // namespace fathom::sysid

#endif  // FATHOM_SYSID_LOG_DATA_H_

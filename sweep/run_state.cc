#include "sweep/run_state.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "sim/atomic_file.h"

namespace fathom::sweep {

namespace fs = std::filesystem;

fs::path RunDir(const std::string& dir, const std::string& id) { return fs::path(dir) / "runs" / id; }
fs::path PartialDir(const std::string& dir, const std::string& id) { return fs::path(dir) / "runs" / (id + ".partial"); }
fs::path StatusPath(const std::string& dir, const std::string& id) { return fs::path(dir) / "status" / (id + ".json"); }
fs::path StatusLogPath(const std::string& dir, const std::string& id) { return fs::path(dir) / "status" / (id + ".log"); }

RunStatus ReadStatus(const std::string& dir, const std::string& id) {
  RunStatus s;
  std::ifstream in(StatusPath(dir, id));
  if (!in) return s;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    s.exit_code = j.at("exit_code");
    s.signal = j.at("signal");
    s.wall_seconds = j.at("wall_seconds");
    s.message = j.at("message");
    s.present = true;
  } catch (const nlohmann::json::exception&) {
    s = RunStatus{};  // unreadable: the run is redone
  }
  return s;
}

void WriteStatus(const std::string& dir, const std::string& id, const RunStatus& s) {
  nlohmann::ordered_json j;
  j["id"] = id;
  j["exit_code"] = s.exit_code;
  j["signal"] = s.signal;
  j["wall_seconds"] = s.wall_seconds;
  j["message"] = s.message;
  WriteFileAtomically(StatusPath(dir, id), j.dump(2) + "\n");
}

bool IsFinished(const std::string& dir, const std::string& id) {
  return ReadStatus(dir, id).present && fs::is_regular_file(RunDir(dir, id) / "summary.json");
}

}  // namespace fathom::sweep

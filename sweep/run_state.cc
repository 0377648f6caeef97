#include "sweep/run_state.h"

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sim/atomic_file.h"
#include "sim/error.h"

namespace fathom::sweep {

namespace fs = std::filesystem;

namespace {

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The run's stderr as its message: trimmed, without the line that names the
// .partial folder (the run is in runs/<id>/ by the time anyone reads it).
std::string Message(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.find("partial output kept in") != std::string::npos) continue;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    out += (out.empty() ? "" : "\n") + line;
  }
  if (out.size() > 4000) out = out.substr(0, 4000) + " ...";
  return out;
}

void RemoveOurs(const fs::path& p) {
  std::error_code ec;
  fs::remove_all(p, ec);
  if (ec) throw InputError(p.string() + ": cannot remove: " + ec.message());
}

}  // namespace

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
    s.worker_pid = j.value("worker_pid", 0);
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
  j["worker_pid"] = s.worker_pid;
  WriteFileAtomically(StatusPath(dir, id), j.dump(2) + "\n");
}

bool IsFinished(const std::string& dir, const std::string& id) {
  return ReadStatus(dir, id).present && fs::is_regular_file(RunDir(dir, id) / "summary.json");
}


RunStatus RecordRun(const std::string& dir, const std::string& id, int exit_code, int signal, double wall_seconds,
                    int worker_pid, const std::string& note) {
  RunStatus s;
  s.present = true;
  s.wall_seconds = wall_seconds;
  s.exit_code = exit_code;
  s.signal = signal;
  s.worker_pid = worker_pid;
  s.message = Message(ReadText(StatusLogPath(dir, id)));
  if (s.signal && s.message.empty()) s.message = std::string("killed by signal ") + strsignal(s.signal);
  if (!note.empty()) s.message = note + (s.message.empty() ? "" : "\n" + s.message);
  const fs::path final_dir = RunDir(dir, id), partial = PartialDir(dir, id);
  RemoveOurs(final_dir);
  std::error_code ec;
  if (fs::exists(partial)) {
    fs::rename(partial, final_dir, ec);
    if (ec) throw InputError(partial.string() + ": cannot rename to " + final_dir.string() + ": " + ec.message());
  }
  WriteStatus(dir, id, s);
  fs::remove(StatusLogPath(dir, id), ec);
  return s;
}

void DiscardRun(const std::string& dir, const std::string& id) {
  RemoveOurs(PartialDir(dir, id));
  std::error_code ec;
  fs::remove(StatusLogPath(dir, id), ec);
}

void ClearRun(const std::string& dir, const std::string& id) {
  RemoveOurs(PartialDir(dir, id));
  RemoveOurs(RunDir(dir, id));
  std::error_code ec;
  fs::remove(StatusPath(dir, id), ec);
}

}  // namespace fathom::sweep

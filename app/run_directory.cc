#include "app/run_directory.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>

#include "sim/atomic_file.h"
#include "sim/error.h"

namespace fathom {
namespace {

namespace fs = std::filesystem;

// Absolute, with symbolic links resolved as far as the path exists.
fs::path Canonical(const fs::path& p) {
  std::error_code ec;
  fs::path a = fs::absolute(p, ec);
  if (ec) a = p;
  fs::path c = fs::weakly_canonical(a, ec);
  return ec ? a.lexically_normal() : c;
}

// `inner` is `outer` or lies below it (component by component).
bool IsWithin(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

std::string NewRunId() {
  std::random_device rd;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%08x%08x", rd(), rd());
  return buf;
}

struct Marker {
  bool valid = false;
  std::string kind, run_id, problem;
};

Marker ReadMarker(const fs::path& dir) {
  Marker m;
  const fs::path p = dir / RunDirectory::kMarker;
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(p, ec))) {
    m.problem = "it has no " + std::string(RunDirectory::kMarker) + " marker";
    return m;
  }
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(ss.str(), nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || j.value("tool", "") != "fathom" || !j.contains("run_id") || !j["run_id"].is_string() ||
      j["run_id"].get<std::string>().empty() || !j.contains("kind") || !j["kind"].is_string()) {
    m.problem = "its " + std::string(RunDirectory::kMarker) + " is not a marker fathom wrote";
    return m;
  }
  m.valid = true;
  m.kind = j["kind"].get<std::string>();
  m.run_id = j["run_id"].get<std::string>();
  return m;
}

// The manifest's complete lines. A line that is not a plain relative path
// inside the directory makes the whole manifest untrusted (empty + problem).
std::set<std::string> ReadManifest(const fs::path& dir, std::string* problem) {
  std::set<std::string> out;
  std::ifstream in(dir / RunDirectory::kManifest, std::ios::binary);
  if (!in) {
    *problem = "it has no " + std::string(RunDirectory::kManifest);
    return out;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  size_t start = 0;
  for (size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1) {
    const std::string line = text.substr(start, nl - start);  // a torn last line (no '\n') is ignored
    const fs::path p(line);
    bool ok = !line.empty() && p.is_relative();
    for (const fs::path& c : p) ok = ok && c != ".." && c != ".";
    if (!ok) {
      *problem = "its " + std::string(RunDirectory::kManifest) + " names '" + line + "', not a file inside it";
      return {};
    }
    out.insert(line);
  }
  return out;
}

// Entries of `dir` (recursive, relative) that are neither the marker, the
// manifest, a listed file or folder, nor a listed file's NAME.tmp.
std::vector<std::string> Unlisted(const fs::path& dir, const std::set<std::string>& listed) {
  std::vector<std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::none, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const std::string rel = it->path().lexically_relative(dir).generic_string();
    const bool is_dir = it->is_directory(ec) && !it->is_symlink(ec);
    const bool known = rel == RunDirectory::kMarker || rel == RunDirectory::kManifest || rel == std::string(RunDirectory::kMarker) + ".tmp" ||
                       (is_dir ? listed.count(rel + "/") > 0
                               : listed.count(rel) > 0 ||
                                     (rel.size() > 4 && rel.compare(rel.size() - 4, 4, ".tmp") == 0 &&
                                      listed.count(rel.substr(0, rel.size() - 4)) > 0));
    if (!known) {
      out.push_back(rel + (is_dir ? "/" : ""));
      if (is_dir) it.disable_recursion_pending();
    }
  }
  if (ec) out.push_back("(cannot list the folder: " + ec.message() + ")");
  return out;
}

// Removes the listed files (and their NAME.tmp), then the listed folders
// deepest first, the marker, the manifest and `dir` itself. True if `dir` is gone.
bool RemoveListed(const fs::path& dir) {
  std::string problem;
  const std::set<std::string> listed = ReadManifest(dir, &problem);
  if (!problem.empty()) return false;
  std::vector<std::string> dirs;
  for (const std::string& rel : listed) {
    if (rel.back() == '/') {
      dirs.push_back(rel);
      continue;
    }
    ::unlink((dir / rel).c_str());
    ::unlink((dir / (rel + ".tmp")).c_str());
  }
  std::sort(dirs.begin(), dirs.end(), [](const std::string& a, const std::string& b) {
    return std::count(a.begin(), a.end(), '/') > std::count(b.begin(), b.end(), '/');
  });
  for (const std::string& d : dirs) ::rmdir((dir / d).c_str());
  ::unlink((dir / RunDirectory::kManifest).c_str());
  ::unlink((dir / RunDirectory::kMarker).c_str());
  return ::rmdir(dir.c_str()) == 0;
}

std::string List(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size() && i < 5; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > 5) s += " and " + std::to_string(names.size() - 5) + " more";
  return s;
}

void CheckReplaceable(const fs::path& target, const std::string& kind, const std::vector<fs::path>& inputs,
                      Marker* marker) {
  const std::string t = target.string();
  const std::string refuse = "--force: refusing to replace " + t + ": ";
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(target, ec)))
    throw InputError(refuse + "it is a symbolic link; give the folder it points to, or another --out");
  const fs::path canon = Canonical(target);
  if (canon == canon.root_path()) throw InputError(refuse + "it is the root folder");
  if (IsWithin(Canonical(fs::current_path(ec)), canon))
    throw InputError(refuse + "it is the current directory or holds it; choose another --out");
  for (const fs::path& in : inputs)
    if (!in.empty() && IsWithin(Canonical(in), canon))
      throw InputError(refuse + "it holds " + in.string() + ", an input of this run; choose another --out");
  *marker = ReadMarker(target);
  if (!marker->valid) {
    std::string hint;
    if (fs::exists(target / "summary.json", ec) || fs::exists(target / "identified.json", ec))
      hint = " (a run of an older fathom has no marker: check it and remove it yourself)";
    throw InputError(refuse + "fathom did not make it (" + marker->problem + ")" + hint +
                     "; choose another --out or remove it yourself");
  }
  if (marker->kind != kind)
    throw InputError(refuse + "it holds the output of `fathom " + marker->kind + "`, not of `fathom " + kind +
                     "`; choose another --out");
  std::string problem;
  const std::set<std::string> listed = ReadManifest(target, &problem);
  if (!problem.empty()) throw InputError(refuse + problem);
  const std::vector<std::string> unlisted = Unlisted(target, listed);
  if (!unlisted.empty())
    throw InputError(refuse + "it holds files fathom did not write (" + List(unlisted) +
                     "); move them elsewhere first");
}

}  // namespace

RunDirectory::RunDirectory(const fs::path& target, bool force, const std::string& kind,
                           const std::vector<fs::path>& inputs)
    : kind_(kind), run_id_(NewRunId()) {
  // "runs/a/" names the folder "runs/a": its sibling must not go inside it.
  target_ = target.lexically_normal();
  if (!target_.has_filename() && target_.has_parent_path()) target_ = target_.parent_path();
  if (target_.empty()) target_ = ".";
  const std::string t = target_.string();
  std::error_code ec;
  const fs::file_status st = fs::status(target_, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) throw InputError(t + ": exists and is not a directory");
    const bool empty = fs::is_empty(target_, ec);
    if (ec) throw InputError(t + ": cannot read the folder: " + ec.message());
    if (!empty && !force)
      throw InputError("output directory " + t + " exists already: pass --force to replace it, or --out to write elsewhere");
    if (!empty) {
      Marker marker;
      CheckReplaceable(target_, kind, inputs, &marker);
      old_run_id_ = marker.run_id;
      replacing_ = true;
    }
  }
  if (replacing_) {
    const fs::path name = Canonical(target_).filename();
    path_ = target_.parent_path() / (name.string() + ".partial-" + run_id_.substr(0, 8));
    if (!fs::create_directory(path_, ec) || ec)
      throw OutputError(path_.string() + ": cannot create the folder for the new run: " +
                        (ec ? ec.message() : std::string("it exists already")));
  } else {
    path_ = target_;
    fs::create_directories(target_, ec);
    if (ec) throw OutputError(t + ": cannot create the run directory: " + ec.message());
  }
  // The marker first: from here on the folder is recognisably fathom's.
  nlohmann::ordered_json m;
  m["tool"] = "fathom";
  m["version"] = FATHOM_VERSION;
  m["kind"] = kind;
  m["run_id"] = run_id_;
  WriteFileAtomically(path_ / kMarker, m.dump(2) + "\n");
  manifest_fd_ = ::open((path_ / kManifest).c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (manifest_fd_ < 0)
    throw OutputError((path_ / kManifest).string() + ": cannot create the manifest: " + std::strerror(errno));
}

RunDirectory::~RunDirectory() {
  if (manifest_fd_ >= 0) ::close(manifest_fd_);
}

void RunDirectory::Register(const std::string& relative) {
  const std::string line = relative + "\n";
  const ssize_t w = ::write(manifest_fd_, line.data(), line.size());
  if (w != static_cast<ssize_t>(line.size()))
    throw OutputError((path_ / kManifest).string() + ": cannot write the manifest: " +
                      std::strerror(w < 0 ? errno : ENOSPC));
}

std::string RunDirectory::Commit() {
  if (!replacing_) return "";
  fs::path old = path_;
  if (::renameat2(AT_FDCWD, path_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) {
    if (errno != EINVAL && errno != ENOSYS)
      throw OutputError(target_.string() + ": cannot swap in the new run from " + path_.string() + ": " +
                        std::strerror(errno) + " (the previous run is unchanged)");
    // A filesystem without RENAME_EXCHANGE: two renames, the old run set aside first.
    old = target_.parent_path() / (Canonical(target_).filename().string() + ".replaced-" + run_id_.substr(0, 8));
    if (std::rename(target_.c_str(), old.c_str()) != 0)
      throw OutputError(target_.string() + ": cannot set the previous run aside: " + std::strerror(errno));
    if (std::rename(path_.c_str(), target_.c_str()) != 0) {
      const int err = errno;
      std::rename(old.c_str(), target_.c_str());
      throw OutputError(target_.string() + ": cannot move the new run in from " + path_.string() + ": " +
                        std::strerror(err) + " (the previous run is back in place)");
    }
  }
  path_ = target_;
  replacing_ = false;
  // Remove the previous run: only if it is still the one checked, only its listed files.
  const Marker m = ReadMarker(old);
  if (m.valid && m.run_id == old_run_id_ && RemoveListed(old)) return "";
  return "the previous run was moved to " + old.string() +
         " and kept there: it holds files fathom did not write (check and remove it yourself)";
}

}  // namespace fathom

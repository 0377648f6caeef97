#include "sweep/slurm.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>

#include "sim/atomic_file.h"
#include "sim/error.h"
#include "sweep/run_state.h"

extern char** environ;

namespace fathom::sweep {
namespace {

namespace fs = std::filesystem;

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string CompressIds(const std::vector<std::string>& ids) {
  std::string out;
  for (size_t i = 0; i < ids.size();) {
    size_t j = i;
    while (j + 1 < ids.size() && std::stoul(ids[j + 1]) == std::stoul(ids[j]) + 1) ++j;
    out += (out.empty() ? "" : ",") + ids[i] + (j > i ? "-" + ids[j] : "");
    i = j + 1;
  }
  return out;
}

SlurmScript WriteSlurmScript(const std::string& dir_in, const Plan& plan, const SlurmOptions& o) {
  const std::string dir = fs::absolute(dir_in).lexically_normal().string();
  std::vector<std::string> todo;
  for (const Plan::Row& r : plan.rows)
    if (!IsFinished(dir, r.id)) todo.push_back(r.id);
  SlurmScript s;
  s.runs = static_cast<int>(todo.size());
  if (todo.empty()) return s;
  std::vector<std::string> chunks;
  for (size_t i = 0; i < todo.size(); i += o.chunk)
    chunks.push_back(CompressIds(std::vector<std::string>(todo.begin() + i, todo.begin() + std::min(todo.size(), i + o.chunk))));
  s.tasks = static_cast<int>(chunks.size());
  const fs::path slurm_dir = fs::path(dir) / "slurm";
  std::error_code ec;
  fs::create_directories(slurm_dir, ec);
  if (ec) throw InputError(slurm_dir.string() + ": cannot create: " + ec.message());
  std::string t = "#!/bin/bash\n";
  t += "# fathom sweep " + plan.name + ": " + std::to_string(s.runs) + " runs in " + std::to_string(s.tasks) +
       " array tasks of up to " + std::to_string(o.chunk) + " (written by `fathom sweep slurm`)\n";
  t += "#SBATCH --job-name=fathom-" + plan.name + "\n";
  t += "#SBATCH --array=0-" + std::to_string(s.tasks - 1) + (o.max_parallel > 0 ? "%" + std::to_string(o.max_parallel) : "") + "\n";
  t += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=" + std::to_string(o.cpus_per_task) + "\n";
  t += "#SBATCH --output=" + (slurm_dir / "%A_%a.out").string() + "\n";
  if (!o.partition.empty()) t += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time.empty()) t += "#SBATCH --time=" + o.time + "\n";
  t += "set -euo pipefail\nchunks=(\n";
  for (const std::string& c : chunks) t += "  " + c + "\n";
  t += ")\nexec " + ShellQuote(o.fathom_exe) + " sweep run " + ShellQuote(dir) +
       " --only \"${chunks[$SLURM_ARRAY_TASK_ID]}\" --jobs " + std::to_string(o.cpus_per_task) + " --quiet\n";
  s.path = (slurm_dir / "sweep.sbatch").string();
  WriteFileAtomically(s.path, t);
  fs::permissions(s.path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add, ec);
  return s;
}

std::string SubmitSlurmScript(const std::string& script) {
  int out[2];
  if (pipe(out) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawn_file_actions_adddup2(&fa, out[1], 2);
  posix_spawn_file_actions_addclose(&fa, out[0]);
  std::string a0 = "sbatch", a1 = "--parsable", a2 = script;
  char* argv[] = {a0.data(), a1.data(), a2.data(), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "sbatch", &fa, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  close(out[1]);
  if (rc != 0) {
    close(out[0]);
    throw InputError("cannot run sbatch (" + std::string(std::strerror(rc)) +
                     "): is Slurm installed and on PATH? The script is " + script + " (submit it with sbatch)");
  }
  std::string text;
  char buf[4096];
  ssize_t n;
  while ((n = read(out[0], buf, sizeof buf)) > 0) text.append(buf, n);
  close(out[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InputError("sbatch refused " + script + ": " + text);
  // --parsable: "jobid" or "jobid;cluster", possibly after warnings on earlier lines.
  const size_t nl = text.rfind('\n');
  std::string id = nl == std::string::npos ? text : text.substr(nl + 1);
  id = id.substr(0, id.find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw InputError("sbatch " + script + ": expected a job id, got '" + text + "'");
  return id;
}

}  // namespace fathom::sweep

// The output directory of `fathom run`, `render` and `identify`, and the one
// rule that keeps a user's files safe in it: fathom replaces only a directory
// it made itself, and removes only the files it wrote there.
//
// - A directory fathom makes gets a marker first, `.fathom-run`: JSON with the
//   tool ("fathom"), its version, the command kind ("run" for run and render,
//   "identify") and a random run id. Then `.fathom-manifest`: one relative path
//   per line, each appended (one write(2)) before fathom creates that file, so
//   after any kill or crash every file fathom made there is listed.
// - Without --force an existing, non-empty directory is refused. With --force
//   it is replaced only if its marker is fathom's (of the same kind) and every
//   entry in it is in its manifest (or is the temporary `NAME.tmp` of one);
//   never `.`, the current directory or a folder holding it, never a folder
//   holding one of the run's input files, never a symbolic link.
// - A replacement is written into a new sibling, `NAME.partial-<id>`. Only when
//   the new run has ended well (Commit) is it swapped in with one
//   renameat2(RENAME_EXCHANGE); the previous run's listed files are then
//   removed, and its folder if that left it empty. A failed, interrupted or
//   crashed run leaves the previous one untouched and its own output in the
//   sibling.
#ifndef FATHOM_APP_RUN_DIRECTORY_H_
#define FATHOM_APP_RUN_DIRECTORY_H_

#include <filesystem>
#include <string>
#include <vector>

namespace fathom {

class RunDirectory {
 public:
  static constexpr const char* kMarker = ".fathom-run";
  static constexpr const char* kManifest = ".fathom-manifest";

  // `kind`: "run" (fathom run and render) or "identify". `inputs`: the files
  // the command reads (world, models, log), which the directory must not hold.
  // Creates the directory (or the sibling of a replacement) with its marker.
  // Throws InputError when the target may not be used, OutputError when it
  // cannot be written.
  RunDirectory(const std::filesystem::path& target, bool force, const std::string& kind,
               const std::vector<std::filesystem::path>& inputs);
  ~RunDirectory();
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  // Where the files go now: the target, or the sibling of a replacement.
  const std::filesystem::path& path() const { return path_; }
  // Where the files end up after Commit (what --out said).
  const std::filesystem::path& target() const { return target_; }
  bool replacing() const { return replacing_; }
  const std::string& run_id() const { return run_id_; }

  // Lists `relative` (a file, or a folder when it ends in '/') in the
  // manifest; call before creating it. Throws OutputError.
  void Register(const std::string& relative);

  // The run ended well: a replacement is swapped in and the previous run's
  // files removed. Returns a warning ("" if none). Throws OutputError when the
  // swap fails (the previous run then stays where it was).
  std::string Commit();

 private:
  std::filesystem::path target_, path_;
  std::string kind_, run_id_;
  bool replacing_ = false;
  std::string old_run_id_;  // the marker's run id of the directory being replaced
  int manifest_fd_ = -1;
};

}  // namespace fathom

#endif  // FATHOM_APP_RUN_DIRECTORY_H_

// Reading an input file: one rule for every file fathom reads (world files,
// URDF models, meshes, the CSV schedules of scripted_wrench, thrust tables,
// identify logs), so a FIFO never blocks a run, /dev/zero never fills the
// memory, and a directory, a device or a file past its bound is refused with
// the same kind of message everywhere.
//
//   An input file must be a regular file (after symbolic links) of at most
//   its kind's bound:
//     world file, URDF model           16 MiB   (the shipped ones are < 40 KiB)
//     mesh, log, CSV schedule, table  256 MiB   (a 6-DOF log at 1 kHz for 1 h is ~250 MB)
//
// How: stat() the path first (no open, so a FIFO or a device is never
// opened), then open it with O_NONBLOCK (a FIFO swapped in after the stat
// cannot block), check the open descriptor with fstat() again, and read at
// most bound + 1 bytes (a file that grows while it is read, e.g. under /proc,
// is refused, never read without end).
//
// Errors are returned as text, without the path: "is a FIFO (named pipe); a
// world file must be a regular file of at most 16 MiB", "cannot read the world
// file: No such file or directory" (a symbolic-link loop: "Too many levels of
// symbolic links"). Callers put the path (and a line, when a file names
// another) in front, in their own error type.
//
// Libraries that open files themselves (assimp) get the path only after
// CheckInputFile has accepted it.
#ifndef FATHOM_INPUT_FILE_H_
#define FATHOM_INPUT_FILE_H_

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>

namespace fathom {

// One kind of input file: what the messages call it and its size bound.
struct InputFileKind {
  const char* what;    // "world file", "mesh", ...
  uint64_t max_bytes;
};

constexpr uint64_t kMiB = uint64_t{1} << 20;
constexpr uint64_t kMaxXmlFileBytes = 16 * kMiB;    // world files, URDF models
constexpr uint64_t kMaxDataFileBytes = 256 * kMiB;  // meshes, logs, CSV schedules and tables
constexpr InputFileKind kWorldFile{"world file", kMaxXmlFileBytes};
constexpr InputFileKind kModelFile{"model file", kMaxXmlFileBytes};
constexpr InputFileKind kMeshFile{"mesh file", kMaxDataFileBytes};
constexpr InputFileKind kLogFile{"log", kMaxDataFileBytes};

namespace detail {

inline std::string Rule(const InputFileKind& kind) {
  return std::string("a ") + kind.what + " must be a regular file of at most " +
         std::to_string(kind.max_bytes / kMiB) + " MiB";
}

// "" when st describes a regular file within the bound, else why not.
inline std::string CheckStat(const struct stat& st, const InputFileKind& kind) {
  const char* type = nullptr;
  if (S_ISDIR(st.st_mode)) type = "is a directory";
  else if (S_ISFIFO(st.st_mode)) type = "is a FIFO (named pipe)";
  else if (S_ISCHR(st.st_mode)) type = "is a character device";
  else if (S_ISBLK(st.st_mode)) type = "is a block device";
  else if (S_ISSOCK(st.st_mode)) type = "is a socket";
  else if (!S_ISREG(st.st_mode)) type = "is not a regular file";
  if (type) return std::string(type) + "; " + Rule(kind);
  if (static_cast<uint64_t>(st.st_size) > kind.max_bytes)
    return "is " + std::to_string(static_cast<uint64_t>(st.st_size) / kMiB) + " MiB; " + Rule(kind);
  return "";
}

inline std::string OsError(int err, const InputFileKind& kind) {
  return std::string("cannot read the ") + kind.what + ": " + std::strerror(err);
}

}  // namespace detail

// "" when path names a regular file within kind's bound (it is not opened),
// else the reason (see above).
inline std::string CheckInputFile(const std::string& path, const InputFileKind& kind) {
  if (path.empty()) return std::string("the path is empty: expected a ") + kind.what;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return detail::OsError(errno, kind);
  return detail::CheckStat(st, kind);
}

// Reads the whole file into *bytes. Returns "" on success, else the reason
// (see above); *bytes is then unspecified.
inline std::string ReadInputFile(const std::string& path, const InputFileKind& kind, std::string* bytes) {
  bytes->clear();
  std::string problem = CheckInputFile(path, kind);
  if (!problem.empty()) return problem;
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return detail::OsError(errno, kind);
  struct stat st {};
  if (::fstat(fd, &st) != 0) problem = detail::OsError(errno, kind);
  if (problem.empty()) problem = detail::CheckStat(st, kind);
  if (problem.empty()) {
    bytes->reserve(static_cast<size_t>(st.st_size));
    char buf[1 << 16];
    while (true) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        problem = detail::OsError(errno, kind);
        break;
      }
      if (n == 0) break;
      bytes->append(buf, static_cast<size_t>(n));
      if (bytes->size() > kind.max_bytes) {
        problem = "grew past " + std::to_string(kind.max_bytes / kMiB) + " MiB while it was read; " + detail::Rule(kind);
        break;
      }
    }
  }
  ::close(fd);
  return problem;
}

}  // namespace fathom

#endif  // FATHOM_INPUT_FILE_H_

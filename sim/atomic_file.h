// Writing a file so that a reader never sees half of it: the text goes to
// `path`.tmp, which is renamed over `path` only once every byte was written
// and the file closed without error. On any failure (a full disk, a missing
// folder, no permission) the temporary is removed, `path` is left as it was,
// and fathom::OutputError names the file and the operating system's reason.
#ifndef FATHOM_SIM_ATOMIC_FILE_H_
#define FATHOM_SIM_ATOMIC_FILE_H_

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "sim/error.h"

namespace fathom {

inline void WriteFileAtomically(const std::filesystem::path& dst, const std::string& text) {
  const std::string tmp = dst.string() + ".tmp";
  const auto fail = [&](const std::string& what, int err) {
    ::unlink(tmp.c_str());
    throw OutputError(dst.string() + ": " + what + ": " + std::strerror(err) +
                      (err == ENOENT ? " (does the folder exist?)" : ""));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    throw OutputError(dst.string() + ": cannot write " + tmp + ": " + std::strerror(err) +
                      (err == ENOENT ? " (does the folder exist?)" : ""));
  }
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t w = ::write(fd, text.data() + done, text.size() - done);
    if (w > 0) {
      done += static_cast<size_t>(w);
    } else if (!(w < 0 && errno == EINTR)) {
      const int err = w < 0 ? errno : ENOSPC;
      ::close(fd);
      fail("cannot write " + tmp, err);
    }
  }
  if (::close(fd) != 0) fail("cannot write " + tmp, errno);
  if (std::rename(tmp.c_str(), dst.c_str()) != 0) fail("cannot replace the file by " + tmp, errno);
}

}  // namespace fathom

#endif  // FATHOM_SIM_ATOMIC_FILE_H_

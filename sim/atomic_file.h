// Writing a file so that a reader never sees half of it: the text goes to
// `path`.tmp, which is then renamed over `path`. On failure the temporary is
// removed, `path` is left as it was, and fathom::InputError names the file.
#ifndef FATHOM_SIM_ATOMIC_FILE_H_
#define FATHOM_SIM_ATOMIC_FILE_H_

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "sim/error.h"

namespace fathom {

inline void WriteFileAtomically(const std::filesystem::path& dst, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path tmp = dst.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError(dst.string(), 0,
                       "cannot write " + tmp.string() + ": " + std::strerror(errno) + " (does the folder exist?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, dst, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(dst.string(), 0, "cannot replace the file by " + tmp.string() + ": " + ec.message());
  }
}

}  // namespace fathom

#endif  // FATHOM_SIM_ATOMIC_FILE_H_

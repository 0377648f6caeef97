// Errors the engine reports to the user. Each maps to a documented exit code
// of `fathom run` (app/exit_codes.h).
#ifndef FATHOM_SIM_ERROR_H_
#define FATHOM_SIM_ERROR_H_

#include <stdexcept>
#include <string>

namespace fathom {

// Bad input: world file, model, plugin, command line. Exit code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  // "file:line: message" (line 0 leaves it out).
  InputError(const std::string& file, int line, const std::string& message)
      : std::runtime_error(Where(file, line) + message) {}

  static std::string Where(const std::string& file, int line) {
    if (file.empty()) return "";
    return line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
  }
};

// The simulation diverged (NaN/Inf or beyond a sanity bound). Exit code 3.
class DivergedError : public std::runtime_error {
 public:
  explicit DivergedError(const std::string& message) : std::runtime_error(message) {}
};

// A plugin failed while the world was running. Exit code 4.
class PluginRuntimeError : public std::runtime_error {
 public:
  explicit PluginRuntimeError(const std::string& message) : std::runtime_error(message) {}
};

// An output (log, summary, frame, identify result) could not be written: the
// message names the file and the operating system's reason. Exit code 5.
class OutputError : public std::runtime_error {
 public:
  explicit OutputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace fathom

#endif  // FATHOM_SIM_ERROR_H_

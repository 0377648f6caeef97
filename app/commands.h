// The fathom subcommands. Each returns the process exit code (exit_codes.h).
#ifndef FATHOM_APP_COMMANDS_H_
#define FATHOM_APP_COMMANDS_H_

#include <string>
#include <vector>

namespace fathom {

int RunCommand(const std::vector<std::string>& args);
int RenderCommand(const std::vector<std::string>& args);
int PluginsCommand(const std::vector<std::string>& args);
int IdentifyCommand(const std::vector<std::string>& args);
int PlotCommand(const std::vector<std::string>& args);
int SweepCommand(const std::vector<std::string>& args);
int BenchCommand(const std::vector<std::string>& args);

}  // namespace fathom

#endif  // FATHOM_APP_COMMANDS_H_

// Exit codes of the fathom CLI (README, "Exit codes").
#ifndef FATHOM_APP_EXIT_CODES_H_
#define FATHOM_APP_EXIT_CODES_H_

namespace fathom {
constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;   // a bug or an I/O failure fathom did not foresee
constexpr int kExitBadInput = 2;   // world, model, plugin or command line
constexpr int kExitDiverged = 3;   // NaN/Inf or a state beyond a sanity bound
constexpr int kExitPluginFailed = 4;  // a plugin failed, crashed, hung (--plugin-timeout) or called exit()
constexpr int kExitWriteFailed = 5;   // an output could not be written (a full disk, no permission)
// A run stopped by SIGINT / SIGTERM exits 128 + the signal number: 130 / 143.
}  // namespace fathom

#endif  // FATHOM_APP_EXIT_CODES_H_

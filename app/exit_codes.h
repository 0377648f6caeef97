// Exit codes of the fathom CLI (README, "Exit codes").
#ifndef FATHOM_APP_EXIT_CODES_H_
#define FATHOM_APP_EXIT_CODES_H_

namespace fathom {
constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;   // a bug or an I/O failure fathom did not foresee
constexpr int kExitBadInput = 2;   // world, model, plugin or command line
constexpr int kExitDiverged = 3;   // NaN/Inf or a state beyond a sanity bound
constexpr int kExitPluginFailed = 4;  // a plugin failed while the world ran
}  // namespace fathom

#endif  // FATHOM_APP_EXIT_CODES_H_

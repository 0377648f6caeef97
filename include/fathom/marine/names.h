// The one table of state and wrench names (marine convention: world NED, body
// FRD at the origin, SI units, radians). Log columns, world-file references,
// sensor keys, metrics and sysid all spell the 12 state variables and the six
// wrench components from here, in the layout of <fathom/signals.h>.
#ifndef FATHOM_MARINE_NAMES_H_
#define FATHOM_MARINE_NAMES_H_

#include <array>
#include <string_view>

#include <fathom/signals.h>

namespace fathom::marine {

// Index i is the state-layout element i (FATHOM_X ... FATHOM_R).
inline constexpr std::array<const char*, FATHOM_STATE_SIZE> kStateNames = {
    "x", "y", "z", "roll", "pitch", "yaw", "u", "v", "w", "p", "q", "r"};
// Index k is the wrench-layout element k (FATHOM_TX ... FATHOM_TN).
inline constexpr std::array<const char*, 6> kWrenchNames = {"X", "Y", "Z", "K", "M", "N"};

// Index of a state name, -1 if it is not one.
inline int StateIndex(std::string_view name) {
  for (int i = 0; i < FATHOM_STATE_SIZE; ++i)
    if (name == kStateNames[static_cast<size_t>(i)]) return i;
  return -1;
}
// Index of a wrench component name (X Y Z K M N), -1 if it is not one.
inline int WrenchIndex(std::string_view name) {
  for (int k = 0; k < 6; ++k)
    if (name == kWrenchNames[static_cast<size_t>(k)]) return k;
  return -1;
}

}  // namespace fathom::marine

#endif  // FATHOM_MARINE_NAMES_H_

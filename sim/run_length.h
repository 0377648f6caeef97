// How many physics steps a run may take. A world whose duration / step is
// beyond kMaxSteps (10^9 steps: about an hour at the ~4 us a step of the
// default world's BlueROV2 costs, longer with a control stack or several
// vehicles) is refused unless the caller allows long runs (`fathom run
// --allow-long`), and the message says how long it would take, from a timing
// of its first steps. Beyond kMaxStepsEver (2^53, where t = k * step stops
// being exact in a double: over a thousand years at 4 us a step) a world is
// refused always, at compile time (Model::Compile), with an estimate from
// kNominalSecondsPerVehicleStep (nothing is built yet to time).
#ifndef FATHOM_SIM_RUN_LENGTH_H_
#define FATHOM_SIM_RUN_LENGTH_H_

#include <cstdint>
#include <string>

namespace fathom {

class Simulation;

constexpr uint64_t kMaxSteps = 1000000000ull;     // without --allow-long
constexpr uint64_t kMaxStepsEver = 1ull << 53;    // ever
// A BlueROV2 Heavy with hydrodynamics, restoring and a scripted wrench, RK4,
// logging at 20 Hz: 3.7 us per step (`fathom run worlds/default.world`,
// summary.json steps_per_second 267038, on the 2-core CI machine under load).
constexpr double kNominalSecondsPerVehicleStep = 4e-6;

// "3.2 hours", "14 days", "3.1e+04 years".
std::string ReadableSeconds(double seconds);

// Throws InputError when sim's world has more than kMaxSteps steps and
// !allow_long, after timing its first steps (at most 0.25 s of wall time or
// 20000 steps): "WORLD:LINE: <physics>: 1e+16 physics steps (duration 1e+07 s
// / step 1e-09 s) is more than the 1e+09 a run may take without --allow-long:
// at 0.84 us per step (the first 20000 steps, timed) it would take about
// 2.7e+02 years". The timed steps leave sim advanced: use it no further.
void CheckRunLength(Simulation& sim, bool allow_long);

}  // namespace fathom

#endif  // FATHOM_SIM_RUN_LENGTH_H_

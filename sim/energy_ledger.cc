#include "sim/energy_ledger.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fathom {

EnergyLedger::EnergyLedger(std::vector<Source> sources)
    : sources_(std::move(sources)), work_(sources_.size(), 0.0), abs_work_(sources_.size(), 0.0) {}

void EnergyLedger::Observe(double t, double kinetic, double potential) {
  if (!started_) {
    started_ = true;
    kinetic0_ = kinetic;
    potential0_ = potential;
    window_start_ = t;
    window_mismatch0_ = 0.0;
  }
  t_ = t;
  kinetic_ = kinetic;
  potential_ = potential;
  kinetic_max_ = std::max(kinetic_max_, kinetic);
  if (first_exceeded_ < 0 && !ok()) first_exceeded_ = t;
  if (t >= window_start_ + kWindow * (1 - 1e-9)) CloseWindow();
}

void EnergyLedger::CloseWindow() {
  const double m = mismatch();
  const double growth = m - window_mismatch0_;
  if (std::fabs(growth) > std::fabs(worst_growth_)) {
    worst_growth_ = growth;
    worst_from_ = window_start_;
    worst_to_ = t_;
  }
  window_start_ = t_;
  window_mismatch0_ = m;
}

double EnergyLedger::mismatch() const {
  double w = 0.0;
  for (size_t i = 0; i < sources_.size(); ++i)
    if (sources_[i].role != Role::kConservative) w += work_[i];
  return kinetic_change() + potential_change() - w;
}

double EnergyLedger::scale() const {
  double through = 0.0;
  for (double a : abs_work_) through += a;
  return std::max(kinetic_max_, through);
}

double EnergyLedger::relative_mismatch() const {
  const double s = scale();
  return s > 0 ? std::fabs(mismatch()) / s : 0.0;
}

bool EnergyLedger::ok() const {
  // A ledger with nothing in it is balanced (tolerance floor: round-off of 1 uJ).
  return std::fabs(mismatch()) <= kTolerance * scale() + 1e-6;
}

std::string EnergyLedger::Warning(const std::string& vehicle, double step) const {
  if (ok()) return "";
  // The window still open at the end counts too.
  EnergyLedger closed = *this;
  closed.CloseWindow();
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "vehicle '%s': the energy ledger is off by %.4g J, %.3g %% of the %.4g J that moved through the "
                "vehicle (tolerance %.3g %%); it first exceeded the tolerance at t=%.6g s and grew most between "
                "t=%.6g s and t=%.6g s (%.4g J). The physics step (%.6g s) may be too large for this vehicle, or a "
                "plugin's wrench does not match its own potential%s",
                vehicle.c_str(), mismatch(), 100.0 * relative_mismatch(), scale(), 100.0 * kTolerance,
                first_exceeded_, closed.worst_from_, closed.worst_to_, closed.worst_growth_, step,
                contact_steps_ ? "; contact impulses, which the ledger cannot see, acted on it too" : "");
  return buf;
}

}  // namespace fathom

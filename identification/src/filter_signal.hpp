#pragma once
// The identification's filter f(s) = ωn² / (s² + 2 ξ ωn s + ωn²), offline, shared by the rigid-body
// fit (fit.cpp) and the valve's (valve_overlap.cpp). Private to the library.

#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

#include "hydroarc/common/velocity_filter.hpp"

namespace hydroarc::detail {

// f(s) applied to a signal with matched initial conditions: the filter starts at rest at
// the signal's first value, so no start-up transient enters the regression. Returns the
// filtered signal and its filtered first and second derivatives (f s x, f s^2 x).
struct Filtered {
  std::vector<double> x, dx, ddx;
};
// The shortest record either regression accepts, s: five periods of the filter's ωn, plus 2 s.
inline double MinimumRecordSeconds(double wn) { return 5.0 * 2.0 * std::numbers::pi / wn + 2.0; }

// Matched initial conditions match the value, not the derivatives: a record that starts in
// motion still kicks the filter. Ten time constants 1/(ξ ωn) of it are left out.
inline std::size_t StartupSamples(double wn, double xi, double T) {
  return static_cast<std::size_t>(std::ceil(10.0 / (xi * wn) / T));
}

inline Filtered FilterSignal(const std::vector<double>& u, double wn, double xi, double T) {
  VelocityFilter f(wn, xi, T);
  Filtered out;
  out.x.reserve(u.size());
  out.dx.reserve(u.size());
  out.ddx.reserve(u.size());
  f.Reset(u.front());
  for (std::size_t k = 0; k < u.size(); ++k) {
    if (k > 0) f.Update(u[k]);
    out.x.push_back(f.position());
    out.dx.push_back(f.velocity());
    out.ddx.push_back(wn * wn * (u[k] - f.position()) - 2 * xi * wn * f.velocity());
  }
  return out;
}

}  // namespace hydroarc::detail

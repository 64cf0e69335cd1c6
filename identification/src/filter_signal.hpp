#pragma once
// The identification's filter f(s) = ωn² / (s² + 2 ξ ωn s + ωn²), offline, shared by the rigid-body
// fit (fit.cpp) and the valve's (valve_overlap.cpp). Private to the library.

#include <vector>

#include "hydroarc/common/velocity_filter.hpp"

namespace hydroarc::detail {

// f(s) applied to a signal with matched initial conditions: the filter starts at rest at
// the signal's first value, so no start-up transient enters the regression. Returns the
// filtered signal and its filtered first and second derivatives (f s x, f s^2 x).
struct Filtered {
  std::vector<double> x, dx, ddx;
};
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

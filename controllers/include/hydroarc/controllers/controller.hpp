#pragma once
// One interface for every controller. At each sample a controller gets what a real one
// gets (measured angle and pressures, the reference with three derivatives, the time) and
// returns a valve voltage, and fills a fixed-size record of its internals for logging: four
// values every controller has, and up to kMaxLogChannels of its own (ARC's θ̂, an observer's
// states), which it names once in Channels() and the trace carries as columns of those names.
// Step() allocates nothing, does no I/O and throws nothing. Nothing of the plant's simulation
// is included here (the measurement is common/'s), so that a controller or a plug-in compiles
// against what a real controller could know.

#include <array>
#include <cstddef>
#include <span>
#include <string_view>

#include "hydroarc/common/measurement.hpp"
#include "hydroarc/trajectories/trajectory.hpp"

namespace hydroarc {

/// Input of one control step.
struct ControlInput {
  double t = 0;          ///< s
  Measurement y;         ///< measured q, p1, p2, ps
  RefSample ref;         ///< q_d and its derivatives
};

/// One value a controller logs of its own: the trace's column `name`. Views of static storage
/// (a string literal), so that a table of them costs nothing per step or per run.
struct LogChannel {
  std::string_view name;         ///< [a-z][a-z0-9_]*, unique within the controller
  std::string_view unit;         ///< "1/s", "Pa", "-"
  std::string_view description;  ///< one line
};

/// A fixed capacity, so that a step writes its channels without allocating.
inline constexpr std::size_t kMaxLogChannels = 16;

/// What a controller reports about itself at one step (for Figures 11-13 and θ̂).
struct ControlLog {
  double u_V = 0;                  ///< the voltage returned
  double feedforward = 0;          ///< ARC: Q_Lda; FF-PID: Kf q̇_d (m^2/s); PID: 0
  double feedback = 0;             ///< ARC: Q_Lds; FF-PID: the PID part (m^2/s); PID: volts
  double qdot_est = 0;             ///< rad/s, the controller's velocity estimate
  /// channels[i] is the value of Channels()[i]; the entries past them are not read.
  std::array<double, kMaxLogChannels> channels{};
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// Called once before the first step with the first measurement and reference.
  virtual void Reset(const ControlInput& first) = 0;
  /// One 1 kHz step: returns the valve voltage (V, the plant saturates at +-U_max).
  virtual double Step(const ControlInput& in, ControlLog& log) noexcept = 0;
  /// The names of what Step() writes to log.channels, in that order; at most kMaxLogChannels
  /// (a run refuses more). Read once per run, before the first step, and kept only for the
  /// run: the table must live as long as the controller (a static one is the usual choice).
  virtual std::span<const LogChannel> Channels() const { return {}; }
};

}  // namespace hydroarc

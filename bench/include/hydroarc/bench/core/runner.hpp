#pragma once
// The closed loop: plant + sensors + controller at the sampling rate, zero-order hold,
// the controller seeing only measured signals. And the open loop of `hydroarc simulate`.

#include <array>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hydroarc/bench/core/metrics.hpp"
#include "hydroarc/bench/core/oscillation.hpp"
#include "hydroarc/bench/core/study_config.hpp"
#include "hydroarc/plant/sampled_plant.hpp"

namespace hydroarc {

/// One logged sample of a closed-loop run.
/// The columns every trace has, in TraceRow's order (the CSV header and the .npy fields); a
/// controller's log channels follow them, so no channel may take one of these names.
inline constexpr std::string_view kTraceColumns[] = {
    "t_s",   "qd_rad", "q_rad",   "q_meas_rad", "e_rad",  "e_true_rad", "u_V",    "p1_Pa",  "p2_Pa",  "ps_Pa",  "xv",
    "q_link_rad", "ff_m2_s", "fb_m2_s"};

struct TraceRow {
  double t = 0, qd = 0, q = 0, q_meas = 0, e = 0, e_true = 0;
  double u_V = 0, p1 = 0, p2 = 0, ps = 0, xv = 0;
  double q_link = 0;  ///< rad, the links' angle (flexible arm; = q when rigid)
  double feedforward = 0, feedback = 0;
};

/// A row's values in the order of kTraceColumns: what a trace file and Python's trace hold.
inline std::array<double, std::size(kTraceColumns)> TraceValues(const TraceRow& r) {
  return {r.t, r.qd, r.q, r.q_meas, r.e, r.e_true, r.u_V, r.p1, r.p2, r.ps, r.xv, r.q_link, r.feedforward, r.feedback};
}

/// Why a run stopped early. A divergence is a result, reported with its time and reason.
struct Divergence {
  bool diverged = false;
  double time_s = 0;
  std::string reason;
};

struct RunResult {
  int set = 0;
  std::string controller;
  Metrics metrics;
  Oscillation oscillation;  ///< a limit cycle in e(t) (none looked for in a diverged run)
  Divergence divergence;
  double rk4_steps_per_period = 0;  ///< the integration's cost (1: one RK4 step per period)
  double stopped_at_s = -1;  ///< ≥ 0: the run stopped early at this sample, as its EarlyStop asked
  std::vector<TraceRow> trace;  ///< empty unless asked for
  /// The names of the controller's log channels (Controller::Channels()); copied, so that a
  /// result outlives its controller.
  std::vector<std::string> channels;
  /// The channels' values beside the trace: channels.size() per trace row, row after row, so
  /// that a run keeps only what its controller logs (PID: nothing; ARC: θ̂1..θ̂7).
  std::vector<double> channel_values;
  /// Trace row k's channel values, in the order of `channels`.
  std::span<const double> ChannelsAt(std::size_t k) const {
    return {channel_values.data() + k * channels.size(), channels.size()};
  }
};

/// The reference of a set (1..4).
std::unique_ptr<Trajectory> MakeTrajectory(const StudyConfig& config, int set_id);

/// The limit-cycle test of a run's error under this config: its sampling, and an amplitude
/// threshold of two encoder counts (four noise deviations, 10 µrad at least) so that the
/// sensor's own hunting is not a cycle.
OscillationSpec OscillationSpecFor(const StudyConfig& config);

/// Checks the state after a period; returns the reason or an empty string.
std::string CheckHealth(const SampledPlant& plant, const JointState& x, double u_V);

/// No stop bound: a run goes to its end (or its divergence).
inline constexpr double kRunToTheEnd = std::numeric_limits<double>::infinity();

/// When a run may end before its reference does: as soon as its verdict is known (the
/// tuning's failed plant, whose cost is fixed whatever the error did next). The metrics then
/// cover the samples up to and with the one it stopped at.
struct EarlyStop {
  /// At the first sample whose measured |e| exceeds this, rad (no limit cycle is looked for).
  double beyond_rad = kRunToTheEnd;
  /// At the end of the window that makes a limit cycle certain (OscillationTracker::Certain):
  /// the result's `oscillation` is then that verdict, on the windows so far.
  bool at_limit_cycle = false;
};

/// Closed-loop run of one controller on one set. Throws std::invalid_argument for an
/// unknown controller; never throws for a diverging run. `stop` may end it early.
RunResult RunClosedLoop(const StudyConfig& config, int set, const std::string& controller, bool keep_trace,
                        EarlyStop stop = {});

/// The same loop with a controller object made elsewhere (e.g. one written in Python), named
/// `name` in the result. It is Reset() at the first sample.
RunResult RunClosedLoop(const StudyConfig& config, int set, const std::string& name, Controller& controller,
                        bool keep_trace, EarlyStop stop = {});

/// The loop itself, on any reference in either posture (a set is one posture, one of the two
/// references and the sensors' noise stream of its number; a test holds a law at rest here).
/// The result's `set` is 0.
RunResult RunClosedLoopOn(const StudyConfig& config, Posture posture, const Trajectory& reference,
                          unsigned sensor_stream, const std::string& name, Controller& controller, bool keep_trace,
                          EarlyStop stop = {});

/// Throws std::invalid_argument naming the controller if its log channels cannot be traced:
/// more than kMaxLogChannels, an empty name, a name of kTraceColumns or one declared twice.
/// RunClosedLoop checks it before the first step.
void CheckLogChannels(const std::string& controller, std::span<const LogChannel> channels);

/// Throws std::invalid_argument, naming it, for a controller that is not registered or whose
/// table the config lacks (a config made before a plug-in was loaded).
void CheckControllersOf(const StudyConfig& config, const std::vector<std::string>& controllers);

/// Every registered controller of `controllers` on every set, over `threads` workers
/// (0: all cores). Results in the order set-major, controller-minor; deterministic.
std::vector<RunResult> RunStudy(const StudyConfig& config, const std::vector<std::string>& controllers,
                                bool keep_traces, unsigned threads = 0);

/// One open-loop sample of `hydroarc simulate`.
struct OpenLoopRow {
  double t = 0, u_V = 0;
  JointState x = JointState::Zero();
  Measurement y;
};
struct OpenLoopResult {
  std::vector<OpenLoopRow> rows;
  Divergence divergence;
};

/// Calls job(i) for i in [0, n) on `threads` workers (0: all cores). Each i runs exactly once;
/// results written by index are deterministic whatever the scheduling. If a job throws, no
/// further job starts and the exception of the lowest index that threw is rethrown here.
void ParallelFor(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& job);

/// Drive the plant with a voltage sequence given at the sample times (ZOH between them).
OpenLoopResult RunOpenLoop(const PlantParams& plant, Posture posture, const std::vector<double>& volts,
                           double initial_angle_rad);

}  // namespace hydroarc

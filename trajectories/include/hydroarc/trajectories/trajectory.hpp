#pragma once
// Reference trajectories for the swing joint, analytic up to the third derivative: the ARC
// law differentiates F_Ld in time, which needs q_d, q̇_d, q̈_d and the jerk of q_d (C^3).

#include <memory>
#include <string>
#include <vector>

#include "hydroarc/common/param.hpp"

namespace hydroarc {

/// The reference at one instant: rad, rad/s, rad/s^2, rad/s^3.
struct RefSample {
  double q = 0, qd = 0, qdd = 0, qddd = 0;
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual RefSample Evaluate(double t) const = 0;
  virtual double duration() const = 0;  ///< s; the study runs the whole of it
  virtual std::string name() const = 0;
};

/// The paper's point-to-point S-curve: rest, a move of `distance` with velocity and
/// acceleration bounded by v_max and a_max, a dwell, the move back, rest. Acceleration
/// rises and falls along a quintic smoothstep over `jerk_time`, so jerk is continuous
/// (q is C^4) and zero at every junction.
struct P2PParams {
  double start_rad = -0.7;
  double distance_rad = 1.4;
  double max_velocity_rad_s = 0.35;
  double max_acceleration_rad_s2 = 0.35;
  double jerk_time_s = 0.4;
  double rest_before_s = 1.0;
  double dwell_s = 2.0;
  double rest_after_s = 2.0;

  template <class V> void visit(V& v) {
    v("start_rad", start_rad, {"rad", "start angle", "chosen: centres the move on q = 0", -3, 3});
    v("distance_rad", distance_rad, {"rad", "move distance", "paper: 1.4 rad", 1e-3, 6});
    v("max_velocity_rad_s", max_velocity_rad_s, {"rad/s", "velocity bound", "paper: 0.35", 1e-3, 10});
    v("max_acceleration_rad_s2", max_acceleration_rad_s2, {"rad/s^2", "acceleration bound", "paper: 0.35", 1e-3, 100});
    v("jerk_time_s", jerk_time_s, {"s", "duration of each acceleration ramp", "chosen: peak jerk 1.6 rad/s^3", 1e-3, 10});
    v("rest_before_s", rest_before_s, {"s", "rest before the first move", "chosen", 0, 100});
    v("dwell_s", dwell_s, {"s", "rest between the move out and the move back", "chosen", 0, 100});
    v("rest_after_s", rest_after_s, {"s", "rest after the move back", "chosen: shows the return to noise level", 0, 100});
  }
};

/// The paper's sine: centre + amplitude w(t) sin(2 pi (t - t0) / period), with w a
/// C^3 window (degree-7 smoothstep) that fades in over `fade_s` from rest and out at the end.
struct SineParams {
  double center_rad = 0.0;
  double amplitude_rad = 0.7;
  double period_s = 6.0;
  int periods = 4;
  double fade_s = 3.0;
  double rest_s = 1.0;

  template <class V> void visit(V& v) {
    v("center_rad", center_rad, {"rad", "centre angle", "chosen: mid stroke", -3, 3});
    v("amplitude_rad", amplitude_rad, {"rad", "amplitude", "paper: 0.7 rad", 1e-3, 3});
    v("period_s", period_s, {"s", "period", "paper: 6 s", 0.01, 1000});
    v("periods", periods, {"-", "periods in all, fades included", "chosen: three at full amplitude", 1, 1000});
    v("fade_s", fade_s, {"s", "fade-in and fade-out window", "chosen: half a period", 0, 1000});
    v("rest_s", rest_s, {"s", "rest before and after", "chosen", 0, 100});
  }
};

struct TrajectoryParams {
  P2PParams p2p;
  SineParams sine;
  template <class V> void visit(V& v) {
    v.section("p2p", p2p);
    v.section("sine", sine);
  }
};

/// Empty if consistent, else "key: reason" (e.g. a_max too small for v_max in jerk_time).
std::string CheckConsistency(const P2PParams& p);
std::string CheckConsistency(const SineParams& p);

std::unique_ptr<Trajectory> MakeP2P(const P2PParams& p);
std::unique_ptr<Trajectory> MakeSine(const SineParams& p);

}  // namespace hydroarc

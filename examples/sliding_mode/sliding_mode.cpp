// A sliding-mode controller as a hydroarc plug-in: it lives outside the tree, knows only the
// installed headers, and runs in the same study, sweep and report as ARC.
//
// With z1 = q - q_d and the integral sliding variable s = ż1 + λ z1 + λi ∫z1 dt (rad/s), the
// load flow it asks for is
//   Q* = Kf (q̇_d - λ z1) - k sat(s / φ)                (m^2/s)
// i.e. the flow that moves the piston at the reference velocity, corrected along the sliding
// surface, plus a switching term smoothed in a boundary layer of width φ (no chattering at
// 1 kHz). The integral term takes out what no flow model knows (friction, gravity offsets).
// The valve inverse (26) of the controller's own model turns Q* into volts.

#include <algorithm>
#include <cmath>
#include <memory>

#include "hydroarc/controllers/plugin.hpp"
#include "hydroarc/plant/actuator_model.hpp"
#include "hydroarc/common/velocity_filter.hpp"

namespace {

using namespace hydroarc;

struct SlidingModeParams {
  double lambda_1_s = 20.0;
  double integral_1_s2 = 6400.0;
  double kf_m2_rad = 0.0012;
  double switching_m2_s = 5e-5;
  double boundary_rad_s = 1.0;
  double velocity_filter_wn_rad_s = 300.0;
  double velocity_filter_xi = 0.707;

  template <class V> void visit(V& v) {
    v("lambda_1_s", lambda_1_s, {"1/s", "slope λ of the sliding surface", "tuned: hydroarc tune --plugin ... --controller smc", kPositive, 1e4});
    v("integral_1_s2", integral_1_s2, {"1/s^2", "weight λi of ∫z1 in s", "tuned", 0, 1e6});
    v("kf_m2_rad", kf_m2_rad, {"m^2/rad", "flow per unit joint velocity Kf", "as FF-PID's Kf", 0, 1});
    v("switching_m2_s", switching_m2_s, {"m^2/s", "switching gain k", "tuned", 0, 1});
    v("boundary_rad_s", boundary_rad_s, {"rad/s", "boundary layer φ of sat(s/φ)", "tuned", 1e-6, 100});
    v("velocity_filter_wn_rad_s", velocity_filter_wn_rad_s, {"rad/s", "differentiator ωn for ż1", "as ARC", 1, 1e5});
    v("velocity_filter_xi", velocity_filter_xi, {"-", "differentiator ξ", "as ARC", 0.05, 5});
  }
};

class SlidingModeController final : public Controller {
 public:
  SlidingModeController(const SlidingModeParams& p, const ActuatorModel& model, double period_s)
      : p_(p), m_(model), filter_(p.velocity_filter_wn_rad_s, p.velocity_filter_xi, period_s), period_(period_s) {}

  void Reset(const ControlInput& first) override {
    filter_.Reset(first.y.q_rad);
    integral_ = 0;
  }

  double Step(const ControlInput& in, ControlLog& log) noexcept override {
    const double q = in.y.q_rad, qdot = filter_.Update(q);
    const double z1 = q - in.ref.q;
    const double s = (qdot - in.ref.qd) + p_.lambda_1_s * z1 + p_.integral_1_s2 * integral_;
    const double ff = p_.kf_m2_rad * (in.ref.qd - p_.lambda_1_s * z1);
    const double sw = -p_.switching_m2_s * std::clamp(s / p_.boundary_rad_s, -1.0, 1.0);
    const double Q = ff + sw;
    const double gain = m_.ValveFlowGain(m_.KinematicsAt(q), in.y.p1_Pa, in.y.p2_Pa, in.y.ps_Pa, Q >= 0);
    const double u = gain > 0 ? Q / gain : 0.0;
    if (std::abs(s) < p_.boundary_rad_s) integral_ += z1 * period_;  // integrate inside the layer only
    log = {};
    log.u_V = u;
    log.feedforward = ff;
    log.feedback = sw;
    log.qdot_est = qdot;
    return u;
  }

 private:
  SlidingModeParams p_;
  ActuatorModel m_;
  VelocityFilter filter_;
  double period_;
  double integral_ = 0;  ///< rad s
};

void RegisterSlidingMode(PluginRegistrar& r) {
  r.Add({.name = "smc",
         .label = "SMC",
         .description = "sliding-mode control in flow with a boundary layer (examples/sliding_mode)",
         .table = "smc",
         .make_table = DefaultTable<SlidingModeParams>,
         .make = [](const ControllerContext& c) -> std::unique_ptr<Controller> {
           return std::make_unique<SlidingModeController>(c.Params<SlidingModeParams>(), c.model, c.period_s);
         },
         .tuning = {{"lambda_1_s", {10, 20, 40, 80, 160}},
                    {"integral_1_s2", {0, 100, 400, 1600, 6400}},
                    {"switching_m2_s", {5e-6, 1.5e-5, 5e-5, 1.5e-4}},
                    {"boundary_rad_s", {0.01, 0.05, 0.2, 0.5, 1.0}}}});
}

}  // namespace

HYDROARC_PLUGIN(RegisterSlidingMode)

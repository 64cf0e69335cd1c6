#pragma once
// The paper's claims (../shared/paper/EQUATIONS.md, "What the paper claims") as executable
// checks on a study's files, each with the claimed and the measured value. The bound (1) and
// the implementation property (θ̂ in bounds) gate `reproduce --check`; claim 2 (back to one
// encoder count at rest) does not (it holds on one study only: gating there would prove
// nothing; the report's Bounds paragraph says why). The comparisons (3-7) are findings,
// reported with pass/fail but not gating: they depend on how the baselines are tuned, which
// the report shows with two tables.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "hydroarc/reports/noise_floor.hpp"
#include "hydroarc/reports/study_data.hpp"

namespace hydroarc::reports {

/// The paper's claim 1: ARC's |e| below this in all four sets, rad. A run fails it when it
/// diverged or its M is not below it.
inline constexpr double kPaperBound_rad = 5e-3;
/// The one test of the bound, wherever it is counted (claim 1, the sweep, the tuning): a run
/// breaks it when it did not end "ok" or its M is not at or below the bound (a NaN M breaks it).
inline bool BreaksBound(bool ok, double max_rad) { return !ok || !(max_rad <= kPaperBound_rad); }

/// The controllers the paper's claims are about (ARC, DRC, PID, FF-PID), by name; any other is
/// marked "not in the paper". reports/ may not include controllers/, whose IsPaperController
/// says the same for the registry.
inline bool IsPaperFamily(std::string_view name) {
  return name == "arc" || name == "drc" || name == "pid" || name == "ffpid";
}

/// A claim's outcome on one study. A *tie*: no comparison contradicts the claim, but at least
/// one lies inside the noise floor, so the data cannot say it holds. *Not testable*: the plant
/// has no mechanism for what the claim describes (the reason is in `measured`).
enum class Outcome { kPass, kFail, kTie, kNotTestable };
const char* OutcomeName(Outcome o);  ///< "pass", "fail", "tie", "not testable"

struct Claim {
  std::string id;        ///< "1", "2", "3", "4a", ...
  std::string text;      ///< the paper's claim
  std::string claimed;   ///< the claimed value or relation
  std::string measured;  ///< what this study measured
  bool pass = false;     ///< outcome == kPass
  bool gating = false;   ///< a failure makes `reproduce --check` exit non-zero
  Outcome outcome = Outcome::kFail;
};

/// What the adaptation would reach on a study's plant, computed by whoever ran the study:
/// θ1..θ3 = [1/J, D_f/J, f/J] of each posture's rigid equivalent, and how much of the
/// rigid-body torque along each set's reference is inertia (what excites θ1). Empty (all 0)
/// when not given: the adaptation claim is then not testable.
struct AdaptationTruth {
  std::array<std::array<double, 3>, 2> theta{};  ///< [Posture A, Posture B][θ1 (1/(kg m^2)), θ2 (1/s), θ3 (rad/s^2)]
  std::array<double, 4> inertia_share{};          ///< Sets 1-4: max|J q̈_d| / max|J q̈_d + D_f q̇_d + f sgn q̇_d|
  bool empty() const { return theta[0][0] == 0 || theta[1][0] == 0; }
};

struct ClaimContext {
  double encoder_resolution_rad = 0;
  std::array<double, 7> theta_min{}, theta_max{};
  double final_rest_window_s = 0.8;  ///< where "back at the noise level" is measured
  double start_window_s = 0.5;       ///< "at a start from standstill": this soon after one
  NoiseFloor noise;                  ///< ties in the comparisons (empty: strict comparisons)
  /// Claim 5 needs a cause of a posture-dependent bias; empty when the plant has one, else why
  /// it has none (the claim is then not testable on it).
  std::string no_posture_bias_mechanism;
  AdaptationTruth truth;             ///< the study's plant (claim 7)
  double on_bound_fraction = 0.1;    ///< claim 7 lists a θ̂ on a bound for more than this share of a run
};

std::vector<Claim> EvaluateClaims(const StudyData& study, const ClaimContext& ctx);

/// Claim 7 alone (ARC's θ̂1..θ̂3 traces against ctx.truth, ARC's μ against DRC's), which
/// EvaluateClaims includes.
Claim EvaluateAdaptationClaim(const StudyData& study, const ClaimContext& ctx);

/// The claims that metrics.csv alone decides (1, 3, 4a, 4b, 4c), in that order: what a sweep
/// evaluates per plant without traces. `study` may then hold metrics only.
std::vector<Claim> EvaluateMetricClaims(const StudyData& study, const NoiseFloor& noise = {});

}  // namespace hydroarc::reports

#pragma once
// The paper's claims (../shared/paper/EQUATIONS.md, "What the paper claims") as executable
// checks on a study's files, each with the claimed and the measured value. The claims that
// are bounds (1, 2) and the implementation property (θ̂ in bounds) gate `reproduce --check`;
// the comparisons (3-6) are findings, reported with pass/fail but not gating: they depend on
// how the baselines are tuned, which the report shows with two tables.

#include <array>
#include <string>
#include <vector>

#include "hydroarc/reports/noise_floor.hpp"
#include "hydroarc/reports/study_data.hpp"

namespace hydroarc::reports {

/// The paper's claim 1: ARC's |e| below this in all four sets, rad. A run fails it when it
/// diverged or its M is not below it.
inline constexpr double kPaperBound_rad = 5e-3;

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

struct ClaimContext {
  double encoder_resolution_rad = 0;
  std::array<double, 7> theta_min{}, theta_max{};
  double final_rest_window_s = 0.8;  ///< where "back at the noise level" is measured
  double start_window_s = 0.5;       ///< "at a start from standstill": this soon after one
  NoiseFloor noise;                  ///< ties in the comparisons (empty: strict comparisons)
  /// Claim 5 needs a cause of a posture-dependent bias; empty when the plant has one, else why
  /// it has none (the claim is then not testable on it).
  std::string no_posture_bias_mechanism;
};

std::vector<Claim> EvaluateClaims(const StudyData& study, const ClaimContext& ctx);

/// The claims that metrics.csv alone decides (1, 3, 4a, 4b, 4c), in that order: what a sweep
/// evaluates per plant without traces. `study` may then hold metrics only.
std::vector<Claim> EvaluateMetricClaims(const StudyData& study, const NoiseFloor& noise = {});

}  // namespace hydroarc::reports

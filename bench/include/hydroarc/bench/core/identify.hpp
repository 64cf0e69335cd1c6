#pragma once
// Identification as the study uses it: run (or read) a record, fit both ways, seed θ̂(0).

#include <optional>
#include <string>

#include "hydroarc/bench/core/study_config.hpp"
#include "hydroarc/identification/identification.hpp"
#include "hydroarc/identification/valve_overlap.hpp"

namespace hydroarc {

struct IdentificationSummary {
  Estimate truth;  ///< the emulated plant's own values (Posture B): J, D_f and the Coulomb level
  std::string truth_offset, truth_spring;  ///< the plant's D1n at q = 0 and hose k, as text ("-" where not constant)
  std::string truth_presliding;            ///< the LuGre bristles' F_c/σ0 (rad), as text ("-" for static friction)
  Estimate paper;           ///< the paper's three-column filtered OLS
  std::string paper_refused;  ///< why that fit was refused (it is then not used); empty if not
  Estimate ols;             ///< the filtered OLS with pre-sliding, a constant load D1n and a spring k q (the default seed)
  Estimate ceres;           ///< the same equation, Huber loss, bounds
  std::string seeded_from;  ///< "ols", "paper" or "ceres"
  std::array<double, 7> theta0{};
  std::size_t samples = 0;
  /// The valve's flow fit of the same record (its overlap); empty where it was refused, with why.
  std::optional<ValveOverlapEstimate> valve;
  std::string valve_refused;
  double truth_overlap = 0;       ///< the plant's own (0 with its spool imperfections off)
  bool overlap_seeds_model = false;  ///< [model] valve_overlap_from = "identification": valve->overlap becomes [model] valve_overlap
};

/// Which fits Identify makes: all three, or only the default OLS that seeds (a sweep's
/// plants need no comparison; the paper's and Ceres' estimates are then left empty).
enum class Fits { kAll, kSeedOnly };

/// Fits `record` (or, if empty, the excitation run on the plant of `config`).
/// Throws std::runtime_error with a clear message on a degenerate record.
IdentificationSummary Identify(const StudyConfig& config, const std::optional<IdentificationRecord>& record,
                               const std::string& seed_from = "ols", Fits fits = Fits::kAll);

/// θ̂(0) for a study: the identification's, or, when it is refused (a record that cannot
/// separate the parameters: rank-deficient, too short, the arm never moving; an excitation
/// that leaves the stroke), the config's own controllers.arc.theta0, with the reason.
struct Seed {
  std::array<double, 7> theta0{};
  std::optional<IdentificationRecord> record;       ///< the excitation run, if it completed
  std::optional<IdentificationSummary> identified;  ///< empty: refused, theta0 is the config's
  std::string refused;                              ///< why; empty when identified
};
Seed SeedFromIdentification(const StudyConfig& config, const std::optional<IdentificationRecord>& record = std::nullopt,
                            const std::string& seed_from = "ols", Fits fits = Fits::kAll);

/// What an identification hands a study, in one place: θ̂(0) to every controller with a seed
/// hook (SeedControllers) and, where `[model] valve_overlap_from = "identification"`, the fitted
/// overlap to `[model] valve_overlap`, the dead-band inverse's o (clamped to [0, kMaxIdentifiedOverlap]).
/// A refused identification or valve fit leaves the config's values: its θ̂(0) and its valve_overlap
/// (the data sheet's; in a tuning, whose base the nominal plant's identification seeded, that fit).
void ApplySeed(StudyConfig& config, const Seed& seed);
inline constexpr double kMaxIdentifiedOverlap = 0.3;  ///< the plant's own bound of a spool's lap
/// The overlap a valve fit hands the inverse: its o clamped to [0, kMaxIdentifiedOverlap].
double InverseOverlap(const ValveOverlapEstimate& valve);

/// The TOML overlay that carries θ̂(0) into `run` and `study` (--identified FILE), with the
/// table of estimates as comments.
std::string IdentifiedToml(const IdentificationSummary& s);

/// Prints the table truth / OLS / Ceres with standard errors and timings.
std::string IdentificationTable(const IdentificationSummary& s);

}  // namespace hydroarc

#pragma once
// results/REPORT.md: what was run, identification, the μ/M/σ tables (Figures 8-10), the
// figures of the paper redrawn, the claims checked, and what differs from the paper.
// Everything comes in as files (the studies) and ready-made tables (the parameters).

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "hydroarc/reports/claims.hpp"

namespace hydroarc::reports {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

/// One study of the report: its files, how it is titled and drawn, and which of its claims
/// gate `reproduce --check`.
struct StudyEntry {
  std::string title;               ///< section heading, e.g. "Rig profile, tuned gains (the default study)"
  std::string label;               ///< short, for the claims table's columns, e.g. "rig, tuned"
  std::filesystem::path dir;       ///< metrics.csv and the traces
  std::string figure_prefix;       ///< "fig", "paper", ...
  bool all_figures = false;        ///< the traces' figures too (Figures 4-7, 11-13, θ̂), not only the bars
  std::vector<std::string> gates;  ///< ids of the gating claims (bounds) that gate on this study
  /// Claims this study cannot evidence: the plant was calibrated on it to show them (e.g. the
  /// paper's gains' error level and where it peaks). Shown, marked, never counted.
  std::vector<std::string> circular;
  AdaptationTruth truth;  ///< the plant's θ1..θ3 per posture (claim 7 and the θ̂ figure); empty: not given
  /// This study rerun with other sensor-noise seeds (metrics.csv's columns and a seed column):
  /// its own ties. Empty: ReportInputs::noise_floor's spreads.
  std::filesystem::path noise_floor;
  bool CalibratedFor(const std::string& claim_id) const {
    return std::find(circular.begin(), circular.end(), claim_id) != circular.end();
  }
};

/// The held-out plants run under one dead-band regime (issue 37): the report compares the
/// rankings of every regime given.
struct RegimeSweep {
  std::string label;          ///< e.g. "with the dead-band inverse"
  std::filesystem::path dir;  ///< a sweep's directory
};

struct ReportInputs {
  std::string commit, date, config_digest, seed;
  std::string profile;   ///< what the default study ran on, one paragraph
  Table plant;           ///< key parameters with units
  Table gains;           ///< every controller's gains, the paper's value and the one used
  Table identification;  ///< truth, OLS, Ceres
  std::string identification_note;
  Table seeds;           ///< which θ̂(0) gives ARC what μ and M (optional: no rows, no table)
  std::vector<StudyEntry> studies;        ///< the default study first
  ClaimContext claim_context;
  std::vector<std::string> differences;   ///< section 6, one paragraph each
  std::filesystem::path sweep_dir;        ///< a sweep's directory for section 7 (empty: no section)
  std::string sweep_replay;               ///< the command prefix that replays one of its runs
  std::string sweep_note;                 ///< a paragraph at the top of section 7 (e.g. its seed against the tuning's)
  /// The same held-out plants under each dead-band regime, the default's (sweep_dir) first;
  /// fewer than two: no comparison.
  std::vector<RegimeSweep> regimes;
  std::filesystem::path noise_floor;      ///< the default study's seeds (empty: no ties); the sweep's ties, and a study's without its own
  /// The tuning's spread over optimiser seeds (make tune-spread's CSV; empty or absent: not shown).
  std::filesystem::path tuning_spread;
};

struct ReportResult {
  std::vector<std::vector<Claim>> claims;  ///< per study, in the order of ReportInputs::studies
  std::vector<std::string> gate_failures;  ///< "claim 2 on rig, tuned: ..." for each gating claim that failed
  bool gating_ok() const { return gate_failures.empty(); }
  std::filesystem::path report;
};

/// Writes out_dir/REPORT.md and out_dir/figures/. The markdown file is written last and
/// atomically: it exists only if every figure could be drawn.
ReportResult WriteReport(const ReportInputs& in, const std::filesystem::path& out_dir);

std::string MarkdownTable(const Table& t);
/// An error in rad as the report's tables print it (2 decimals, exponent); "diverged" if not finite.
std::string SciOrDiverged(double v);

}  // namespace hydroarc::reports

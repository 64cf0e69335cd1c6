#pragma once
// `hydroarc reproduce`: identification, the six studies (rig and ideal, tuned and other
// gains, with and without the dead-band inverse), a sweep over a population of plants in each regime, the report and the claims check, into one
// output directory.

#include <filesystem>
#include <string>
#include <vector>

#include "hydroarc/bench/core/study_config.hpp"

// Declared, not included: hydroarc_reports is hydroarc_reproduce's private dependency, so a user of this
// header who calls GainsTable includes hydroarc/reports/report.hpp and links hydroarc_reports.
namespace hydroarc::reports {
struct Table;
}

namespace hydroarc {

/// Runs everything; returns the process exit code (0, or 1 when `check` is set and a gating
/// claim failed). Progress goes to stdout.
/// `config_paths`: --config files, read in turn (LoadStudyConfig).
int Reproduce(const std::vector<std::string>& config_paths, const std::filesystem::path& out_dir, bool check,
              unsigned threads, std::size_t sweep_plants = 64);

/// The report's table of gains: the paper's four against the paper's values (`used` the default
/// study's, `nominal` the one-plant tuning's, `paper` the paper's), then every other registered
/// controller's table, row by row, as "LABEL (not in the paper)". Exposed so that a test can
/// register a fifth controller and find it there.
reports::Table GainsTable(const StudyConfig& used, const StudyConfig& nominal, const StudyConfig& paper);

/// The report's profile note ("**Plant profile: `rig`.** The rig's effects ...: flexible links
/// on, ...") and its table of the plant, each effect of PlantEffects() a row. Exposed so that
/// a test can register an effect and find it in both.
std::string ProfileNote(const PlantParams& p);
reports::Table PlantTable(const PlantParams& p);

/// The default study's title names every registered controller that is not the paper's and
/// whose gains bench/configs/population_tuned.toml does not hold:
/// "; SMC (not in the paper) with its own defaults", or "" when there is none.
std::string NotInThePaperNote();

/// The paper's gains as shipped in bench/configs/paper_gains.toml (embedded at build time).
const char* PaperGainsToml();

}  // namespace hydroarc

#pragma once
// `hydroarc reproduce`: identification, the four studies (rig and ideal, tuned and other
// gains), a sweep over a population of plants, the report and the claims check, into one
// output directory.

#include <filesystem>
#include <string>

namespace hydroarc {

/// Runs everything; returns the process exit code (0, or 1 when `check` is set and a gating
/// claim failed). Progress goes to stdout.
int Reproduce(const std::string& config_path, const std::filesystem::path& out_dir, bool check, unsigned threads,
              std::size_t sweep_plants = 64);

/// The paper's gains as shipped in bench/configs/paper_gains.toml (embedded at build time).
const char* PaperGainsToml();

}  // namespace hydroarc

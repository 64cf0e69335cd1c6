#pragma once
// Figures drawn by gnuplot from CSV files that stay beside them (PNG and SVG of each).

#include <filesystem>
#include <string>
#include <vector>

#include "hydroarc/reports/study_data.hpp"

namespace hydroarc::reports {

/// Writes `name`.csv (the data), `name`.gp (the script) and runs gnuplot to make `name`.png
/// and `name`.svg in `dir`. Throws std::runtime_error if gnuplot is missing or fails.
void Plot(const std::filesystem::path& dir, const std::string& name, const std::string& csv_text,
          const std::string& script_body);

/// The figures of a study. Returns the figure names written (without extension).
std::vector<std::string> DrawStudyFigures(const StudyData& s, const std::filesystem::path& dir,
                                          const std::string& prefix, const std::string& title, bool all,
                                          double encoder_resolution_rad);

}  // namespace hydroarc::reports

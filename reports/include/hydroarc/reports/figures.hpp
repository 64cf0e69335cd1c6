#pragma once
// Figures drawn by gnuplot from CSV files that stay beside them (PNG and SVG of each).

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "hydroarc/reports/claims.hpp"
#include "hydroarc/reports/study_data.hpp"

namespace hydroarc::reports {

/// Writes `name`.csv (the data), `name`.gp (the script) and runs gnuplot to make `name`.png
/// and `name`.svg in `dir`. Throws std::runtime_error if gnuplot is missing or fails.
void Plot(const std::filesystem::path& dir, const std::string& name, const std::string& csv_text,
          const std::string& script_body);

/// What the figures draw beside a study's own files: lines of reference values.
struct FigureContext {
  double encoder_resolution_rad = 0;             ///< Figure 13's dashed ±1 count
  std::array<double, 7> theta_min{}, theta_max{};  ///< ARC's projection bounds (the θ̂ figure)
  AdaptationTruth truth;                          ///< the plant's θ1..θ3 per posture (none drawn when empty)
};

/// The figures of a study. Returns the figure names written (without extension).
std::vector<std::string> DrawStudyFigures(const StudyData& s, const std::filesystem::path& dir,
                                          const std::string& prefix, const std::string& title, bool all,
                                          const FigureContext& context);

}  // namespace hydroarc::reports

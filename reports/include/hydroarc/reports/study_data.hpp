#pragma once
// A study as the reports see it: the files a study wrote (metrics.csv and one trace per run,
// .npy or CSV), read back. Nothing here knows how the runs were simulated.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace hydroarc::reports {

/// One row of metrics.csv.
struct MetricsRow {
  int set = 0;
  std::string trajectory, posture, controller, status;
  double mu = 0, max = 0, sigma = 0, rms = 0, mean_e = 0;
  bool limit_cycle = false;  ///< the run's error holds a sustained line (absent column: false)
  double oscillation_Hz = 0, oscillation_amp_rad = 0;
};

/// A numeric CSV: header names and columns.
struct Columns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> data;  ///< data[column][row]
  const std::vector<double>& operator[](const std::string& name) const;
  std::size_t rows() const { return data.empty() ? 0 : data.front().size(); }
};

/// Writes `text` to a temporary beside `path`, then renames it over `path`: the file exists
/// whole or not at all. Throws std::runtime_error naming the path.
void WriteTextAtomically(const std::filesystem::path& path, const std::string& text);

/// The fields of one CSV line; a field in double quotes may hold commas.
std::vector<std::string> SplitCsv(const std::string& line);

/// Reads a CSV whose fields are all numbers; throws std::runtime_error naming file and line.
Columns ReadNumericCsv(const std::filesystem::path& path);

/// The report's names for the controllers, from the controllers.csv (name,label,description)
/// that a study or a sweep writes beside its metrics: the registry's, so a plug-in's label
/// appears too. A name the file does not hold (or a directory without one) is shown as it is.
struct ControllerLabels {
  std::map<std::string, std::string> label;
  std::string operator()(const std::string& name) const;
};
ControllerLabels ReadControllerLabels(const std::filesystem::path& dir);

/// The colour of the i-th controller in every figure (the paper's four first: red, blue, green, orange).
const char* ControllerColour(std::size_t i);

struct StudyData {
  std::filesystem::path dir;
  std::vector<MetricsRow> metrics;
  std::vector<std::string> controllers;  ///< in file order
  ControllerLabels labels;
  const MetricsRow& At(int set, const std::string& controller) const;
  /// The trace of one run, trace_setN_NAME.npy or else .csv (read on first use).
  const Columns& Trace(int set, const std::string& controller) const;

 private:
  mutable std::map<std::string, Columns> traces_;
};

StudyData ReadStudy(const std::filesystem::path& dir);

/// From the set's own rows of metrics.csv: "Set 1: P2P, Posture A", or short "Set 1 (P2P, A)".
std::string SetTitle(const StudyData& s, int set, bool short_form = false);

}  // namespace hydroarc::reports

#pragma once
// File output that is all or nothing: written to a temporary beside the target, then
// renamed over it, so a failed run never leaves a half-written CSV behind.

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "hydroarc/identification/identification.hpp"

namespace hydroarc {

/// Calls `write` on a stream to a temporary file and renames it to `path` when it returns.
/// Throws std::runtime_error (naming the path) if the file cannot be written.
void WriteFileAtomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

/// A text field of our own CSVs: in double quotes, with no quote or line break inside (each
/// becomes '); the reports' reader takes no escapes.
std::string CsvField(std::string text);

/// The whole text of a file; throws std::runtime_error naming it if it cannot be read.
std::string ReadTextFile(const std::filesystem::path& path);

/// A voltage sequence given at arbitrary increasing times (CSV with header t_s,u_V),
/// resampled by zero-order hold at `period` from t = 0 to the last time given.
/// Throws std::runtime_error naming the file, line and reason on malformed input.
std::vector<double> ReadVoltageCsv(const std::string& path, double period_s);

/// An identification record: t_s,u_V,q_meas_rad,p1_meas_Pa,p2_meas_Pa, one row per sample at
/// a constant period (the period is taken from the first two rows).
void WriteRecordCsv(const std::filesystem::path& path, const IdentificationRecord& r);
IdentificationRecord ReadRecordCsv(const std::string& path);

}  // namespace hydroarc

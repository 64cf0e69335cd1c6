#pragma once
// Traces as NumPy's .npy files (format version 1.0): a table of named float64 columns, one
// record per row, written and read without formatting a number. `np.load(path)` gives a
// structured array whose fields are the column names; `pandas.DataFrame(np.load(path))` a
// table. The format: https://numpy.org/doc/stable/reference/generated/numpy.lib.format.html
//
// A study's traces are ~80 MB of numbers (seven laws); as CSV text their formatting cost ~3x the study's
// simulation, as .npy they cost a copy. CSV stays one flag away (`hydroarc study --traces csv`).

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "hydroarc/reports/study_data.hpp"

namespace hydroarc::reports {

/// The .npy header (magic, version, length and the dict, padded to 64 bytes) of `rows` records
/// with one native-endian float64 field per name. Throws std::invalid_argument for a name that
/// is empty or holds a quote or a backslash, or a header longer than version 1.0 allows.
std::string NpyHeader(std::span<const std::string_view> names, std::size_t rows);

/// Writes names.size() columns of `row_major` (rows × columns values, row after row) to
/// `path`, whole or not at all (AtomicFile).
void WriteNpy(const std::filesystem::path& path, std::span<const std::string_view> names,
              std::span<const double> row_major);

/// Reads a .npy file of this kind (a 1-D structured array of native float64 fields, C order):
/// its columns by name. Anything else (another dtype, a truncated file) is refused with the
/// path and the reason (std::runtime_error).
Columns ReadNpy(const std::filesystem::path& path);

}  // namespace hydroarc::reports

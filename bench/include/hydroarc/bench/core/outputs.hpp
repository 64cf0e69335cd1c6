#pragma once
// The CSV files a run or a study writes (the inputs of reports/).

#include <filesystem>
#include <span>
#include <vector>

#include "hydroarc/bench/core/runner.hpp"

namespace hydroarc {

/// A run's trace, one row per sample, columns t_s, qd_rad, q_rad, q_meas_rad, e_rad, e_true_rad,
/// u_V, p1_Pa, p2_Pa, ps_Pa, xv, q_link_rad, ff_m2_s, fb_m2_s, then one per log channel
/// of the run's controller's log channels (ARC and DRC: theta1..theta7; PID none): as CSV text
/// (each column at a precision of its own), or as a NumPy .npy file of float64 fields (every
/// bit; reports/npy.hpp), which costs a copy instead of ~130 ns a number. Throws
/// std::logic_error for a run whose channel values are not one row per sample.
void WriteTraceCsv(const std::filesystem::path& path, const RunResult& run);
void WriteTraceNpy(const std::filesystem::path& path, const RunResult& run);

enum class TraceFormat { kNpy, kCsv };

/// set,trajectory,posture,controller,mu_rad,max_rad,sigma_rad,rms_rad (+ status columns)
void WriteMetricsCsv(const std::filesystem::path& path, const std::vector<RunResult>& runs);

/// name,label,description of each named controller, from the registry: the report's labels.
std::string ControllersCsv(const std::vector<std::string>& names);

/// A study's files: one trace per run that kept one (trace_setN_NAME.npy or .csv, each with its
/// own controller's channels, written on `threads` workers, 0: all cores), metrics.csv and
/// controllers.csv, in `dir`.
void WriteStudyFiles(const std::filesystem::path& dir, const std::vector<RunResult>& runs,
                     TraceFormat format = TraceFormat::kNpy, unsigned threads = 0);

/// One column of an open-loop trace: its name (with its unit), the printf-style precision
/// it is written with, and the value it takes from a row. The one list of what `hydroarc
/// simulate` writes and Python's simulate() returns.
struct OpenLoopColumn {
  const char* name;
  const char* format;  ///< fmt spec, e.g. "{:.7g}"
  double (*get)(const OpenLoopRow&);
};
std::span<const OpenLoopColumn> OpenLoopColumns();

/// The plant's states (q, q̇, the links' angle and rate, p1, p2, ps, the spool and its rate)
/// and the sensors' readings, one row per sample: the columns of OpenLoopColumns().
void WriteOpenLoopCsv(const std::filesystem::path& path, const OpenLoopResult& r);

}  // namespace hydroarc

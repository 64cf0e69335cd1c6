#include "hydroarc/bench/core/outputs.hpp"

#include <algorithm>
#include <array>
#include <iterator>
#include <string_view>
#include <vector>
#include <stdexcept>

#include <fmt/compile.h>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

#include "hydroarc/bench/core/files.hpp"
#include "hydroarc/reports/atomic_file.hpp"
#include "hydroarc/reports/npy.hpp"

namespace hydroarc {

namespace {

void CheckChannelValues(const RunResult& run) {
  if (run.channel_values.size() != run.trace.size() * run.channels.size() || run.channels.size() > kMaxLogChannels)
    throw std::logic_error(fmt::format("trace of '{}': its channels' values are not one row per sample", run.controller));
}

}  // namespace

void WriteTraceCsv(const std::filesystem::path& path, const RunResult& run) {
  CheckChannelValues(run);
  // Formatted into memory, written in one piece: an ostream per number cost 3x as much.
  fmt::memory_buffer buf;
  fmt::format_to(std::back_inserter(buf), "{}", fmt::join(kTraceColumns, ","));
  for (const std::string& c : run.channels) fmt::format_to(std::back_inserter(buf), ",{}", c);
  buf.push_back('\n');
  // Compiled formats (fmt/compile.h): the same text, without parsing the format per row.
  for (std::size_t k = 0; k < run.trace.size(); ++k) {
    const TraceRow& r = run.trace[k];
    fmt::format_to(std::back_inserter(buf),
                   FMT_COMPILE("{:.4f},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{:.7g},{:.7g},{:.7g},{:.6g},{:.9g},{:.6g},{:.6g}"),
                   r.t, r.qd, r.q, r.q_meas, r.e, r.e_true, r.u_V, r.p1, r.p2, r.ps, r.xv, r.q_link, r.feedforward,
                   r.feedback);
    for (double v : run.ChannelsAt(k)) fmt::format_to(std::back_inserter(buf), FMT_COMPILE(",{:.8g}"), v);
    buf.push_back('\n');
  }
  WriteFileAtomically(path, [&](std::ostream& os) { os.write(buf.data(), static_cast<std::streamsize>(buf.size())); });
}

void WriteTraceNpy(const std::filesystem::path& path, const RunResult& run) {
  CheckChannelValues(run);
  std::vector<std::string_view> names(std::begin(kTraceColumns), std::end(kTraceColumns));
  names.insert(names.end(), run.channels.begin(), run.channels.end());
  // Row by row into the file's buffer: a study's traces are ~80 MB, and a copy of them in one
  // array first cost as much again in fresh pages.
  constexpr std::size_t kFixed = std::size(kTraceColumns);
  std::array<double, kFixed + kMaxLogChannels> row{};
  const std::size_t width = names.size();
  reports::AtomicFile file(path);
  file.Write(reports::NpyHeader(names, run.trace.size()));
  for (std::size_t k = 0; k < run.trace.size(); ++k) {
    const auto fixed = TraceValues(run.trace[k]);
    std::copy(fixed.begin(), fixed.end(), row.begin());
    const std::span<const double> own = run.ChannelsAt(k);
    std::copy(own.begin(), own.end(), row.begin() + kFixed);
    file.Write({reinterpret_cast<const char*>(row.data()), width * sizeof(double)});
  }
  file.Commit();
}

void WriteMetricsCsv(const std::filesystem::path& path, const std::vector<RunResult>& runs) {
  WriteFileAtomically(path, [&](std::ostream& os) {
    os << "set,trajectory,posture,controller,mu_rad,max_rad,sigma_rad,rms_rad,mean_e_rad,status,diverged_at_s,reason,"
          "limit_cycle,oscillation_Hz,oscillation_amp_rad\n";
    for (const RunResult& r : runs) {
      const ExperimentSet& set = SetById(r.set);
      fmt::print(os, "{},{},{},{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{},{},\"{}\",{:d},{:.4g},{:.4g}\n", r.set, set.trajectory,
                 PostureName(set.posture), r.controller, r.metrics.mu_rad, r.metrics.max_rad, r.metrics.sigma_rad,
                 r.metrics.rms_rad, r.metrics.mean_e_rad, r.divergence.diverged ? "diverged" : "ok",
                 r.divergence.diverged ? fmt::format("{:.3f}", r.divergence.time_s) : "", r.divergence.reason,
                 r.oscillation.limit_cycle, r.oscillation.frequency_Hz, r.oscillation.amplitude_rad);
    }
  });
}

void WriteStudyFiles(const std::filesystem::path& dir, const std::vector<RunResult>& runs, TraceFormat format,
                     unsigned threads) {
  // Each trace has the columns every run has, then its own controller's channels (ARC's
  // theta1..theta7; none for PID): a trace holds what its run logged, as Python's run dict.
  ParallelFor(runs.size(), threads, [&](std::size_t i) {  // rethrows the first failed write
    if (runs[i].trace.empty()) return;
    const std::string stem = fmt::format("trace_set{}_{}", runs[i].set, runs[i].controller);
    if (format == TraceFormat::kCsv) WriteTraceCsv(dir / (stem + ".csv"), runs[i]);
    else WriteTraceNpy(dir / (stem + ".npy"), runs[i]);
  });
  std::vector<std::string> names;
  for (const RunResult& r : runs)
    if (std::find(names.begin(), names.end(), r.controller) == names.end()) names.push_back(r.controller);
  WriteFileAtomically(dir / "controllers.csv", [&](std::ostream& os) { os << ControllersCsv(names); });
  WriteMetricsCsv(dir / "metrics.csv", runs);
}

std::string ControllersCsv(const std::vector<std::string>& names) {
  std::string csv = "name,label,description\n";
  for (const std::string& n : names) {
    const ControllerEntry& e = ControllerNamed(n);
    csv += fmt::format("{},{},{}\n", n, CsvField(ControllerLabel(e)), CsvField(e.description));
  }
  return csv;
}

std::span<const OpenLoopColumn> OpenLoopColumns() {
  using R = OpenLoopRow;
  static constexpr OpenLoopColumn kColumns[] = {
      {"t_s", "{:.4f}", [](const R& r) { return r.t; }},
      {"u_V", "{:.6g}", [](const R& r) { return r.u_V; }},
      {"q_rad", "{:.9g}", [](const R& r) { return r.x[kQ]; }},
      {"qdot_rad_s", "{:.7g}", [](const R& r) { return r.x[kQdot]; }},
      {"q_link_rad", "{:.9g}", [](const R& r) { return r.x[kQLink]; }},
      {"q_link_dot_rad_s", "{:.7g}", [](const R& r) { return r.x[kQLinkDot]; }},
      {"p1_Pa", "{:.7g}", [](const R& r) { return r.x[kP1]; }},
      {"p2_Pa", "{:.7g}", [](const R& r) { return r.x[kP2]; }},
      {"ps_Pa", "{:.7g}", [](const R& r) { return r.x[kPs]; }},  // the state (constant without the supply)
      {"xv", "{:.6g}", [](const R& r) { return r.x[kXv]; }},
      {"xv_dot_1_s", "{:.6g}", [](const R& r) { return r.x[kXvDot]; }},
      {"q_meas_rad", "{:.9g}", [](const R& r) { return r.y.q_rad; }},
      {"p1_meas_Pa", "{:.7g}", [](const R& r) { return r.y.p1_Pa; }},
      {"p2_meas_Pa", "{:.7g}", [](const R& r) { return r.y.p2_Pa; }},
      {"ps_meas_Pa", "{:.7g}", [](const R& r) { return r.y.ps_Pa; }},
  };
  return kColumns;
}

void WriteOpenLoopCsv(const std::filesystem::path& path, const OpenLoopResult& r) {
  const std::span<const OpenLoopColumn> columns = OpenLoopColumns();
  std::string buf;
  for (const OpenLoopColumn& c : columns) buf += fmt::format("{}{}", buf.empty() ? "" : ",", c.name);
  buf += '\n';
  for (const OpenLoopRow& row : r.rows) {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (i) buf += ',';
      fmt::format_to(std::back_inserter(buf), fmt::runtime(columns[i].format), columns[i].get(row));
    }
    buf += '\n';
  }
  WriteFileAtomically(path, [&](std::ostream& os) { os << buf; });
}

}  // namespace hydroarc

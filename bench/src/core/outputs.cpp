#include "hydroarc/bench/core/outputs.hpp"

#include <algorithm>
#include <iterator>
#include <string_view>
#include <vector>
#include <stdexcept>

#include <fmt/compile.h>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

#include "hydroarc/bench/core/files.hpp"
#include "hydroarc/reports/npy.hpp"

namespace hydroarc {

namespace {


// For each channel column, the index of that channel in run.channels, or -1: the run's
// controller has none of that name and the column holds zeros. (A channel named like a trace
// column was refused when the run started: CheckLogChannels.)
std::vector<int> ChannelSlots(const RunResult& run, std::span<const std::string> columns) {
  for (const std::string& c : columns)
    if (std::find(std::begin(kTraceColumns), std::end(kTraceColumns), c) != std::end(kTraceColumns))
      throw std::logic_error(fmt::format("trace of '{}': channel column '{}' is a trace column", run.controller, c));
  for (const std::string& c : run.channels)
    if (std::find(columns.begin(), columns.end(), c) == columns.end())
      throw std::logic_error(fmt::format("trace of '{}': its channel '{}' has no column", run.controller, c));
  std::vector<int> slots;
  for (const std::string& c : columns) {
    const auto it = std::find(run.channels.begin(), run.channels.end(), c);
    slots.push_back(it == run.channels.end() ? -1 : static_cast<int>(it - run.channels.begin()));
  }
  return slots;
}

double Channel(const TraceRow& r, int slot) { return slot < 0 ? 0.0 : r.channels[static_cast<std::size_t>(slot)]; }

}  // namespace

std::vector<std::string> TraceChannelColumns(std::span<const RunResult> runs) {
  std::vector<std::string> columns;
  for (const RunResult& r : runs)
    for (const std::string& c : r.channels)
      if (std::find(columns.begin(), columns.end(), c) == columns.end()) columns.push_back(c);
  return columns;
}

void WriteTraceCsv(const std::filesystem::path& path, const RunResult& run) {
  WriteTraceCsv(path, run, run.channels);
}

void WriteTraceCsv(const std::filesystem::path& path, const RunResult& run, std::span<const std::string> channels) {
  const std::vector<int> slots = ChannelSlots(run, channels);
  // Formatted into memory, written in one piece: an ostream per number cost 3x as much.
  fmt::memory_buffer buf;
  fmt::format_to(std::back_inserter(buf), "{}", fmt::join(kTraceColumns, ","));
  for (const std::string& c : channels) fmt::format_to(std::back_inserter(buf), ",{}", c);
  buf.push_back('\n');
  // Compiled formats (fmt/compile.h): the same text, without parsing the format per row.
  for (const TraceRow& r : run.trace) {
    fmt::format_to(std::back_inserter(buf),
                   FMT_COMPILE("{:.4f},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{:.7g},{:.7g},{:.7g},{:.6g},{:.9g},{:.6g},{:.6g}"),
                   r.t, r.qd, r.q, r.q_meas, r.e, r.e_true, r.u_V, r.p1, r.p2, r.ps, r.xv, r.q_link, r.feedforward,
                   r.feedback);
    for (int slot : slots) fmt::format_to(std::back_inserter(buf), FMT_COMPILE(",{:.8g}"), Channel(r, slot));
    buf.push_back('\n');
  }
  WriteFileAtomically(path, [&](std::ostream& os) { os.write(buf.data(), static_cast<std::streamsize>(buf.size())); });
}

void WriteTraceNpy(const std::filesystem::path& path, const RunResult& run) {
  WriteTraceNpy(path, run, run.channels);
}

void WriteTraceNpy(const std::filesystem::path& path, const RunResult& run, std::span<const std::string> channels) {
  const std::vector<int> slots = ChannelSlots(run, channels);
  std::vector<std::string_view> names(std::begin(kTraceColumns), std::end(kTraceColumns));
  names.insert(names.end(), channels.begin(), channels.end());
  std::vector<double> values;
  values.reserve(run.trace.size() * names.size());
  for (const TraceRow& r : run.trace) {
    values.insert(values.end(), {r.t, r.qd, r.q, r.q_meas, r.e, r.e_true, r.u_V, r.p1, r.p2, r.ps, r.xv, r.q_link,
                                 r.feedforward, r.feedback});
    for (int slot : slots) values.push_back(Channel(r, slot));
  }
  if (values.size() != run.trace.size() * names.size())
    throw std::logic_error("WriteTraceNpy: a trace row's values do not match its columns");
  reports::WriteNpy(path, names, values);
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
  // Every trace of a study has the same columns, so that they stack and a reader finds
  // theta1 in a PID trace too (zeros), as before the channels were the controllers' own.
  const std::vector<std::string> channels = TraceChannelColumns(runs);
  ParallelFor(runs.size(), threads, [&](std::size_t i) {  // rethrows the first failed write
    if (runs[i].trace.empty()) return;
    const std::string stem = fmt::format("trace_set{}_{}", runs[i].set, runs[i].controller);
    if (format == TraceFormat::kCsv) WriteTraceCsv(dir / (stem + ".csv"), runs[i], channels);
    else WriteTraceNpy(dir / (stem + ".npy"), runs[i], channels);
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

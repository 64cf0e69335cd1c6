#include "hydroarc/reports/study_data.hpp"

#include <algorithm>
#include <fstream>
#include <utility>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "hydroarc/reports/atomic_file.hpp"
#include "hydroarc/reports/npy.hpp"

namespace hydroarc::reports {

void WriteTextAtomically(const std::filesystem::path& path, const std::string& text) {
  AtomicFile file(path);
  file.Write(text);
  file.Commit();
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) out.push_back(std::exchange(field, {}));
    else if (c != '\r') field += c;
  }
  out.push_back(field);
  return out;
}

const std::vector<double>& Columns::operator[](const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return data[i];
  throw std::runtime_error(fmt::format("no column '{}'", name));
}

Columns ReadNumericCsv(const std::filesystem::path& path) {
  std::ifstream is(path);
  if (!is) throw std::runtime_error(fmt::format("{}: cannot open", path.string()));
  std::string line;
  Columns c;
  if (!std::getline(is, line)) throw std::runtime_error(fmt::format("{}: empty", path.string()));
  c.names = SplitCsv(line);
  c.data.resize(c.names.size());
  for (int n = 2; std::getline(is, line); ++n) {
    const auto f = SplitCsv(line);
    if (f.size() != c.names.size())
      throw std::runtime_error(fmt::format("{}: line {}: {} fields, expected {}", path.string(), n, f.size(), c.names.size()));
    for (std::size_t i = 0; i < f.size(); ++i) c.data[i].push_back(std::stod(f[i]));
  }
  return c;
}

const MetricsRow& StudyData::At(int set, const std::string& controller) const {
  for (const auto& m : metrics)
    if (m.set == set && m.controller == controller) return m;
  throw std::runtime_error(fmt::format("{}: no metrics for set {} / {}", dir.string(), set, controller));
}

const Columns& StudyData::Trace(int set, const std::string& controller) const {
  // A study writes its traces as .npy by default and as CSV on request; either is read.
  const std::string key = fmt::format("trace_set{}_{}", set, controller);
  auto it = traces_.find(key);
  if (it == traces_.end()) {
    const auto npy = dir / (key + ".npy");
    it = traces_.emplace(key, std::filesystem::exists(npy) ? ReadNpy(npy) : ReadNumericCsv(dir / (key + ".csv"))).first;
  }
  return it->second;
}

std::string ControllerLabels::operator()(const std::string& name) const {
  const auto it = label.find(name);
  return it == label.end() || it->second.empty() ? name : it->second;
}

ControllerLabels ReadControllerLabels(const std::filesystem::path& dir) {
  ControllerLabels l;
  const auto path = dir / "controllers.csv";
  std::ifstream is(path);
  if (!is) return l;
  std::string line;
  std::getline(is, line);
  if (SplitCsv(line).size() < 2 || SplitCsv(line)[0] != "name")
    throw std::runtime_error(fmt::format("{}: not a hydroarc controllers file (header name,label,...)", path.string()));
  for (int n = 2; std::getline(is, line); ++n) {
    const auto f = SplitCsv(line);
    if (f.size() < 2) throw std::runtime_error(fmt::format("{}: line {}: too few fields", path.string(), n));
    l.label[f[0]] = f[1];
  }
  return l;
}

const char* ControllerColour(std::size_t i) {
  static const char* colours[] = {"#d62728", "#1f77b4", "#2ca02c", "#ff7f0e",
                                  "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};
  return colours[i % (sizeof colours / sizeof *colours)];
}

std::string SetTitle(const StudyData& s, int set, bool short_form) {
  for (const auto& m : s.metrics)
    if (m.set == set) {
      const std::string traj = m.trajectory == "p2p" ? "P2P" : m.trajectory;
      return short_form ? fmt::format("Set {} ({}, {})", set, traj, m.posture)
                        : fmt::format("Set {}: {}, Posture {}", set, traj, m.posture);
    }
  return fmt::format("Set {}", set);
}

StudyData ReadStudy(const std::filesystem::path& dir) {
  StudyData s;
  s.dir = dir;
  const auto path = dir / "metrics.csv";
  std::ifstream is(path);
  if (!is) throw std::runtime_error(fmt::format("{}: cannot open", path.string()));
  std::string line;
  std::getline(is, line);
  const auto head = SplitCsv(line);
  if (head.size() < 10 || head[0] != "set" || head[4] != "mu_rad")
    throw std::runtime_error(fmt::format("{}: not a hydroarc metrics file", path.string()));
  // The limit-cycle columns are read by name: a study written before them has none.
  const auto named = [&](const char* name) {
    const auto it = std::find(head.begin(), head.end(), name);
    return it == head.end() ? head.size() : static_cast<std::size_t>(it - head.begin());
  };
  const std::size_t c_cycle = named("limit_cycle"), c_hz = named("oscillation_Hz"), c_amp = named("oscillation_amp_rad");
  for (int n = 2; std::getline(is, line); ++n) {
    const auto f = SplitCsv(line);
    if (f.size() < 10 || f.size() != head.size())
      throw std::runtime_error(fmt::format("{}: line {}: {} fields, the header {}", path.string(), n, f.size(), head.size()));
    MetricsRow m{std::stoi(f[0]), f[1], f[2], f[3], f[9], std::stod(f[4]), std::stod(f[5]), std::stod(f[6]),
                 std::stod(f[7]), std::stod(f[8])};
    if (c_cycle < f.size() && c_hz < f.size() && c_amp < f.size())
      m.limit_cycle = f[c_cycle] == "1", m.oscillation_Hz = std::stod(f[c_hz]), m.oscillation_amp_rad = std::stod(f[c_amp]);
    if (std::find(s.controllers.begin(), s.controllers.end(), m.controller) == s.controllers.end())
      s.controllers.push_back(m.controller);
    s.metrics.push_back(m);
  }
  s.labels = ReadControllerLabels(dir);
  return s;
}

}  // namespace hydroarc::reports

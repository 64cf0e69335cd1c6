#include "hydroarc/reports/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "hydroarc/reports/claims.hpp"
#include "hydroarc/reports/figures.hpp"

namespace hydroarc::reports {


namespace {

constexpr int kSets = 4;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A CSV read line by line: its header handed to `head`, then each row's fields to `row`.
template <class Head, class Row>
void ForEachRow(const std::filesystem::path& path, Head&& head, Row&& row) {
  std::ifstream is(path);
  if (!is) throw std::runtime_error(fmt::format("{}: cannot open", path.string()));
  std::string line;
  if (!std::getline(is, line)) throw std::runtime_error(fmt::format("{}: empty", path.string()));
  const std::vector<std::string> header = SplitCsv(line);
  head(header);
  for (std::size_t n = 0; std::getline(is, line); ++n) {
    const std::vector<std::string> f = SplitCsv(line);
    if (f.size() != header.size())
      throw std::runtime_error(fmt::format("{}: line {}: {} fields, the header {}", path.string(), n + 2, f.size(), header.size()));
    row(f, n);
  }
}

std::size_t Column(const std::vector<std::string>& header, const std::string& name, const std::filesystem::path& path) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) throw std::runtime_error(fmt::format("{}: no column '{}'", path.string(), name));
  return static_cast<std::size_t>(it - header.begin());
}

double Number(const std::string& s, const std::filesystem::path& path, std::size_t row) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  throw std::runtime_error(fmt::format("{}: line {}: '{}' is not a number", path.string(), row + 2, s));
}

// Average ranks (1-based) of v, ties sharing their mean rank; +inf ranks last.
std::vector<double> Ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = 0.5 * static_cast<double>(i + j) + 1.0;
    i = j + 1;
  }
  return r;
}

}  // namespace

double Quantile(std::vector<double>& v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double h = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  if (v[hi] == v[lo]) return v[lo];  // and between two infinities (diverged runs), not NaN
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

double Spearman(const std::vector<double>& x, const std::vector<double>& y) {
  for (const auto* v : {&x, &y})
    for (double e : *v)
      if (std::isnan(e)) return std::nan("");  // ranks of a NaN mean nothing (and std::sort needs an order)
  const std::vector<double> rx = Ranks(x), ry = Ranks(y);
  const double n = static_cast<double>(x.size());
  const double mean = (n + 1) / 2;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (rx[i] - mean) * (ry[i] - mean);
    sxx += (rx[i] - mean) * (rx[i] - mean);
    syy += (ry[i] - mean) * (ry[i] - mean);
  }
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
}

double ClopperPearsonUpper(std::size_t k, std::size_t n, double confidence) {
  if (n == 0 || k >= n) return 1.0;
  // P(X ≤ k | n, p) falls with p: bisect on it (terms by lgamma, summed in the log domain's
  // safe range: every term is below 1).
  auto cdf = [&](double p) {
    double sum = 0;
    const double N = static_cast<double>(n);
    for (std::size_t i = 0; i <= k; ++i) {
      const double x = static_cast<double>(i);
      sum += std::exp(std::lgamma(N + 1) - std::lgamma(x + 1) - std::lgamma(N - x + 1) + x * std::log(p) +
                      (N - x) * std::log1p(-p));
    }
    return sum;
  };
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double mid = 0.5 * (lo + hi);
    (cdf(mid) > 1.0 - confidence ? lo : hi) = mid;
  }
  return hi;
}

std::pair<double, double> Wilson(std::size_t passed, std::size_t n) {
  if (n == 0) return {0.0, 1.0};
  constexpr double z = 1.959963984540054;
  const double N = static_cast<double>(n), p = static_cast<double>(passed) / N;
  const double denom = 1 + z * z / N;
  const double centre = (p + z * z / (2 * N)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / N + z * z / (4 * N * N)) / denom;
  // At 0 or n of n one end is 0 or 1 exactly; rounding would leave 1e-17 there.
  return {passed == 0 ? 0.0 : std::max(0.0, centre - half), passed == n ? 1.0 : std::min(1.0, centre + half)};
}

double SpearmanThreshold(std::size_t n, double alpha, std::size_t tests) {
  if (n < 3 || tests == 0) return 1.0;
  const double tail = alpha / (2.0 * static_cast<double>(tests));  // two-sided, per test
  double lo = 0, hi = 40;  // z with P(Z > z) = tail, by bisection on the normal's tail
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(mid / std::sqrt(2.0)) > tail ? lo : hi) = mid;
  }
  return std::min(1.0, 0.5 * (lo + hi) / std::sqrt(static_cast<double>(n) - 1.0));
}

SweepData ReadSweep(const std::filesystem::path& dir) {
  SweepData d;
  d.dir = dir;
  d.labels = ReadControllerLabels(dir);
  const auto plants_path = dir / "plants.csv", runs_path = dir / "runs.csv";
  std::map<std::uint64_t, std::size_t> index;
  std::size_t id_col = 0;
  auto plants_header = [&](const std::vector<std::string>& header) {
    if (header.size() < 3 || header[0] != "plant" || header[1] != "noise_seed")
      throw std::runtime_error(fmt::format("{}: not a hydroarc sweep's plants file", plants_path.string()));
    id_col = Column(header, "identification", plants_path);
    d.parameters.assign(header.begin() + 2, header.begin() + static_cast<std::ptrdiff_t>(id_col));
  };
  ForEachRow(plants_path, plants_header, [&](const std::vector<std::string>& r, std::size_t n) {
    const auto id = static_cast<std::uint64_t>(Number(r[0], plants_path, n));
    index[id] = d.plants.size();
    d.plants.push_back(id);
    std::vector<double> values;
    for (std::size_t j = 2; j < id_col; ++j) values.push_back(Number(r[j], plants_path, n));
    d.drawn.push_back(std::move(values));
    d.identification.push_back(r[id_col]);
  });
  std::size_t c_plant = 0, c_set = 0, c_ctrl = 0, c_mu = 0, c_max = 0, c_sigma = 0, c_rms = 0, c_mean = 0, c_status = 0,
              c_reason = 0, c_cycle = 0, c_osc_hz = 0, c_osc_amp = 0;
  bool has_cycles = false;  // a sweep written before the limit-cycle test has none of its columns
  auto runs_header = [&](const std::vector<std::string>& h) {
    c_plant = Column(h, "plant", runs_path), c_set = Column(h, "set", runs_path), c_ctrl = Column(h, "controller", runs_path);
    c_mu = Column(h, "mu_rad", runs_path), c_max = Column(h, "max_rad", runs_path), c_sigma = Column(h, "sigma_rad", runs_path);
    c_rms = Column(h, "rms_rad", runs_path), c_mean = Column(h, "mean_e_rad", runs_path);
    c_status = Column(h, "status", runs_path), c_reason = Column(h, "reason", runs_path);
    has_cycles = std::find(h.begin(), h.end(), "limit_cycle") != h.end();
    if (has_cycles)
      c_cycle = Column(h, "limit_cycle", runs_path), c_osc_hz = Column(h, "oscillation_Hz", runs_path),
      c_osc_amp = Column(h, "oscillation_amp_rad", runs_path);
  };
  ForEachRow(runs_path, runs_header, [&](const std::vector<std::string>& r, std::size_t n) {
    SweepRun run;
    run.plant = static_cast<std::uint64_t>(Number(r[c_plant], runs_path, n));
    if (!index.count(run.plant))
      throw std::runtime_error(fmt::format("{}: line {}: plant {} is not in plants.csv", runs_path.string(), n + 2, run.plant));
    run.set = static_cast<int>(Number(r[c_set], runs_path, n));
    auto c = std::find(d.controllers.begin(), d.controllers.end(), r[c_ctrl]);
    if (c == d.controllers.end()) c = d.controllers.insert(d.controllers.end(), r[c_ctrl]);
    run.controller = static_cast<std::uint32_t>(c - d.controllers.begin());
    run.mu = Number(r[c_mu], runs_path, n);
    run.max = Number(r[c_max], runs_path, n);
    run.sigma = Number(r[c_sigma], runs_path, n);
    run.rms = Number(r[c_rms], runs_path, n);
    run.mean_e = Number(r[c_mean], runs_path, n);
    run.ok = r[c_status] == "ok";
    if (has_cycles) {
      run.limit_cycle = Number(r[c_cycle], runs_path, n) != 0;
      run.oscillation_Hz = static_cast<float>(Number(r[c_osc_hz], runs_path, n));
      run.oscillation_amp_rad = static_cast<float>(Number(r[c_osc_amp], runs_path, n));
    }
    if (!run.ok) d.reasons[d.runs.size()] = r[c_reason];
    d.runs.push_back(run);
  });
  return d;
}

namespace {

// The runs of each (controller, set) cell, in file order: one pass over runs.csv.
void SummariseCells(const SweepData& d, SweepSummary& s) {
  std::vector<std::vector<const SweepRun*>> by_cell(d.controllers.size() * kSets);
  for (const SweepRun& r : d.runs)
    if (r.set >= 1 && r.set <= kSets) by_cell[r.controller * kSets + static_cast<std::size_t>(r.set - 1)].push_back(&r);
  for (std::uint32_t ci = 0; ci < d.controllers.size(); ++ci)
    for (int set = 1; set <= kSets; ++set) {
      SweepCell cell;
      cell.controller = d.controllers[ci];
      cell.set = set;
      std::vector<double> mu, max;
      for (const SweepRun* run : by_cell[ci * kSets + static_cast<std::size_t>(set - 1)]) {
        const SweepRun& r = *run;
        ++cell.runs;
        cell.limit_cycles += r.ok && r.limit_cycle;
        cell.above_bound += BreaksBound(r.ok, r.max);
        if (!r.ok) ++cell.diverged;
        else mu.push_back(r.mu), max.push_back(r.max);
      }
      std::tie(cell.above_lo, cell.above_hi) = Wilson(cell.above_bound, cell.runs);
      auto quantiles = [](std::vector<double>& v) {
        return Quantiles{Quantile(v, 0.05), Quantile(v, 0.25), Quantile(v, 0.5), Quantile(v, 0.75), Quantile(v, 0.95)};
      };
      cell.mu = quantiles(mu);
      cell.max = quantiles(max);
      s.cells.push_back(cell);
    }
}

// Claims, plant by plant, from its rows as a study's metrics (runs.csv is plant-major; one
// plant's study in memory at a time).
void SummariseClaims(const SweepData& d, const NoiseFloor& noise, SweepSummary& s) {
  for (std::size_t begin = 0; begin < d.runs.size();) {
    std::size_t end = begin;
    StudyData plant;
    plant.controllers = d.controllers;
    for (; end < d.runs.size() && d.runs[end].plant == d.runs[begin].plant; ++end) {
      const SweepRun& r = d.runs[end];
      plant.metrics.push_back({r.set, "", "", d.controllers[r.controller], r.ok ? "ok" : "diverged", r.mu, r.max, r.sigma,
                               r.rms, r.mean_e});
    }
    begin = end;
    std::vector<Claim> claims;
    try {
      claims = EvaluateMetricClaims(plant, noise);
    } catch (const std::runtime_error&) {  // a plant without all of its runs
      continue;
    }
    if (s.claims.empty())
      for (const Claim& c : claims) s.claims.push_back({c.id, c.text});
    for (std::size_t k = 0; k < claims.size(); ++k) {
      ++s.claims[k].plants;
      s.claims[k].passed += claims[k].pass;
      s.claims[k].tied += claims[k].outcome == Outcome::kTie;
    }
  }
  for (ClaimRate& c : s.claims) std::tie(c.lo, c.hi) = Wilson(c.passed, c.plants);
}

// The paper's bound, plant by plant: a diverged run or an M above it in any set fails it.
void SummariseBound(const SweepData& d, SweepSummary& s) {
  for (std::uint32_t ci = 0; ci < d.controllers.size(); ++ci) {
    BoundRate b;
    b.controller = d.controllers[ci];
    std::map<std::uint64_t, bool> failed;  // plant -> failed
    std::vector<double> mu, max;  // every run of the controller, a diverged one as +∞
    for (const SweepRun& r : d.runs) {
      if (r.controller != ci) continue;
      bool& f = failed[r.plant];
      f = f || BreaksBound(r.ok, r.max);
      mu.push_back(r.ok ? r.mu : kInf);
      max.push_back(r.ok ? r.max : kInf);
      b.limit_cycles += r.ok && r.limit_cycle;
    }
    b.plants = failed.size();
    for (const auto& [plant, f] : failed)
      if (f) ++b.failing, b.failing_plants.push_back(plant);
    b.upper99 = ClopperPearsonUpper(b.failing, b.plants);
    b.mu_p50 = Quantile(mu, 0.5);
    b.max_p50 = Quantile(max, 0.5);
    b.max_p95 = Quantile(max, 0.95);
    s.bound.push_back(std::move(b));
  }
}

// The median worst_M of the fifth of `valid` plants with the lowest drawn value of parameter j,
// and of the fifth with the highest (ties in the drawn value by plant order).
FifthsRatio Fifths(const SweepData& d, std::vector<std::size_t> valid, const std::vector<double>& worst_M,
                   std::uint32_t ci, std::size_t j) {
  std::stable_sort(valid.begin(), valid.end(), [&](std::size_t a, std::size_t b) { return d.drawn[a][j] < d.drawn[b][j]; });
  const std::size_t n = valid.size() / 5;
  std::vector<double> bottom, top;
  for (std::size_t k = 0; k < n; ++k) bottom.push_back(worst_M[valid[k]]), top.push_back(worst_M[valid[valid.size() - 1 - k]]);
  FifthsRatio f{d.controllers[ci], d.parameters[j], n, kNaN, kNaN};
  if (n > 0) f.bottom_M = Quantile(bottom, 0.5), f.top_M = Quantile(top, 0.5);
  return f;
}

// Per controller, from its M over the sets per plant (a diverged run counts as the largest;
// invalid draws, never run, take no part): the Spearman ρ of every drawn parameter with it
// (s.sensitivities, sorted by |ρ| within each controller), its three worst plants (s.tail)
// and its worst run (s.worst).
void SummariseWorstPlants(const SweepData& d, SweepSummary& s) {
  std::map<std::uint64_t, std::size_t> row_of;  // plant -> its row of plants.csv
  for (std::size_t i = 0; i < d.plants.size(); ++i) row_of[d.plants[i]] = i;
  std::vector<std::size_t> valid;
  for (std::size_t i = 0; i < d.plants.size(); ++i)
    if (d.Valid(i)) valid.push_back(i);
  for (std::uint32_t ci = 0; ci < d.controllers.size(); ++ci) {
    std::vector<double> worst_M(d.plants.size(), 0.0);
    std::vector<int> worst_set(d.plants.size(), 1);
    std::vector<std::size_t> worst_run(d.plants.size(), d.runs.size());
    for (std::size_t k = 0; k < d.runs.size(); ++k) {
      const SweepRun& r = d.runs[k];
      if (r.controller != ci) continue;
      const std::size_t i = row_of.at(r.plant);
      const double m = r.ok ? r.max : kInf;
      if (m > worst_M[i] || worst_run[i] == d.runs.size()) worst_M[i] = m, worst_set[i] = r.set, worst_run[i] = k;
    }
    std::vector<double> y;
    for (std::size_t i : valid) y.push_back(worst_M[i]);
    for (std::size_t j = 0; j < d.parameters.size(); ++j) {
      std::vector<double> x;
      for (std::size_t i : valid) x.push_back(d.drawn[i][j]);
      s.sensitivities.push_back({d.controllers[ci], d.parameters[j], Spearman(x, y)});
      if (d.parameters[j] == kOverlapParameter) s.overlap_fifths.push_back(Fifths(d, valid, worst_M, ci, j));
    }
    std::vector<std::size_t> by_M = valid;  // the tail: worst first, ties by plant order
    std::stable_sort(by_M.begin(), by_M.end(), [&](std::size_t a, std::size_t b) { return worst_M[a] > worst_M[b]; });
    for (std::size_t k = 0; k < std::min<std::size_t>(3, by_M.size()); ++k) {
      bool cycles = false;
      for (const SweepRun& r : d.runs)
        cycles = cycles || (r.controller == ci && r.plant == d.plants[by_M[k]] && r.limit_cycle);
      s.tail.push_back({d.controllers[ci], by_M[k], worst_M[by_M[k]], cycles});
    }
    if (!valid.empty()) {
      std::size_t w = valid.front();
      for (std::size_t i : valid)
        if (worst_M[i] > worst_M[w]) w = i;
      const auto why = d.reasons.find(worst_run[w]);
      s.worst.push_back({d.controllers[ci], d.plants[w], worst_set[w], worst_M[w],
                         why == d.reasons.end() ? "ok" : "diverged: " + why->second});
    }
  }
  std::stable_sort(s.sensitivities.begin(), s.sensitivities.end(), [&](const Sensitivity& a, const Sensitivity& b) {
    const auto ca = std::find(d.controllers.begin(), d.controllers.end(), a.controller);
    const auto cb = std::find(d.controllers.begin(), d.controllers.end(), b.controller);
    return ca != cb ? ca < cb : std::abs(a.rho) > std::abs(b.rho);
  });
}

}  // namespace

SweepSummary Summarise(const SweepData& d, const NoiseFloor& noise) {
  SweepSummary s;
  s.plants = d.plants.size();
  for (std::size_t i = 0; i < d.plants.size(); ++i) s.invalid += !d.Valid(i);
  SummariseCells(d, s);
  SummariseClaims(d, noise, s);
  SummariseBound(d, s);
  SummariseWorstPlants(d, s);
  return s;
}

void WriteSweepSummary(const SweepSummary& s, const std::filesystem::path& dir) {
  std::string summary =
      "controller,set,runs,diverged,divergence_rate,mu_p05_rad,mu_p50_rad,mu_p95_rad,max_p05_rad,max_p50_rad,max_p95_rad\n";
  for (const SweepCell& c : s.cells)
    summary += fmt::format("{},{},{},{},{:.6g},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}\n", c.controller, c.set, c.runs,
                           c.diverged, c.runs ? static_cast<double>(c.diverged) / static_cast<double>(c.runs) : 0.0,
                           c.mu.p05, c.mu.p50, c.mu.p95, c.max.p05, c.max.p50, c.max.p95);
  std::string claims = "claim,passed,plants,rate,wilson95_lo,wilson95_hi,text\n";
  for (const ClaimRate& c : s.claims)
    claims += fmt::format("{},{},{},{:.6g},{:.6g},{:.6g},\"{}\"\n", c.id, c.passed, c.plants,
                          c.plants ? static_cast<double>(c.passed) / static_cast<double>(c.plants) : 0.0, c.lo, c.hi, c.text);
  std::string sens = "controller,parameter,spearman_rho_M\n";
  for (const Sensitivity& c : s.sensitivities) sens += fmt::format("{},{},{:.6f}\n", c.controller, c.parameter, c.rho);
  WriteTextAtomically(dir / "summary.csv", summary);
  WriteTextAtomically(dir / "claims.csv", claims);
  WriteTextAtomically(dir / "sensitivities.csv", sens);
  if (s.overlap_fifths.empty()) return;
  std::string fifths = "controller,parameter,plants_per_fifth,bottom_fifth_median_M_rad,top_fifth_median_M_rad,ratio\n";
  for (const FifthsRatio& f : s.overlap_fifths)
    fifths += fmt::format("{},{},{},{:.6e},{:.6e},{:.4f}\n", f.controller, f.parameter, f.plants_per_fifth, f.bottom_M,
                          f.top_M, f.ratio());
  WriteTextAtomically(dir / "overlap_fifths.csv", fifths);
}

namespace {

std::string Sci(double v) { return SciOrDiverged(v); }

// M, μ, the share above the bound and the limit cycles, per controller and set; then what a
// limit cycle is, for the tables after it.
std::string CellsTable(const SweepData& d, const SweepSummary& s) {
  std::string md;
  Table t;
  t.header = {"controller", "set", "M median [5%, 95%] (rad)", "μ median [5%, 95%] (rad)",
              fmt::format("M > {:.0e} rad or diverged [95% Wilson]", kPaperBound_rad), "diverged", "limit cycles"};
  for (const SweepCell& c : s.cells)
    t.rows.push_back({d.labels(c.controller), fmt::format("{}", c.set),
                      fmt::format("{} [{}, {}]", Sci(c.max.p50), Sci(c.max.p05), Sci(c.max.p95)),
                      fmt::format("{} [{}, {}]", Sci(c.mu.p50), Sci(c.mu.p05), Sci(c.mu.p95)),
                      fmt::format("{} of {} ({:.1f}% [{:.1f}%, {:.1f}%])", c.above_bound, c.runs,
                                  c.runs ? 100.0 * static_cast<double>(c.above_bound) / static_cast<double>(c.runs) : 0.0,
                                  100 * c.above_lo, 100 * c.above_hi),
                      fmt::format("{} of {}", c.diverged, c.runs), fmt::format("{} of {}", c.limit_cycles, c.runs)});
  md += MarkdownTable(t) + "\n";
  md += "A *limit cycle* is a run that neither diverged nor settled: its error holds one line between 7 and 250 Hz, "
        "above two encoder counts, over at least a quarter of the run and three seconds in a row "
        "(bench/include/hydroarc/bench/core/oscillation.hpp). Its M may stay below the paper's bound; it is still not a "
        "working loop.\n\n";
  return md;
}

// Every limit cycle of every controller, with the command that replays its first: none left out.
std::string LimitCyclesTable(const SweepData& d, const std::string& replay) {
  std::string md;
  Table lt;
  lt.header = {"controller", "runs", "plant, set: frequency, amplitude", "replay the first"};
  for (std::uint32_t ci = 0; ci < d.controllers.size(); ++ci) {
    std::string list;
    std::size_t n = 0;
    const SweepRun* first = nullptr;
    for (const SweepRun& r : d.runs)
      if (r.controller == ci && r.ok && r.limit_cycle) {
        if (!first) first = &r;
        list += fmt::format("{}{}, {}: {:.0f} Hz, {:.1e} rad", n++ ? "; " : "", r.plant, r.set, r.oscillation_Hz,
                            r.oscillation_amp_rad);
      }
    if (first)
      lt.rows.push_back({d.labels(d.controllers[ci]), fmt::format("{}", n), list,
                         fmt::format("`{} --plant {} --set {} --controller {}`", replay, first->plant, first->set,
                                     d.controllers[ci])});
  }
  md += lt.rows.empty() ? "No run holds a limit cycle.\n\n" : "Every run that holds a limit cycle:\n\n" + MarkdownTable(lt) + "\n";
  return md;
}

// The paper's bound as a guarantee: failing plants per family and the Clopper-Pearson bound.
std::string BoundTable(const SweepData& d, const SweepSummary& s) {
  std::string md;
  md += fmt::format("**The paper's bound across the plants** (claim 1 as a guarantee): a plant fails for a controller if "
                    "one of its four runs diverged or has M > {:.0e} rad. The bound is the one-sided 99% Clopper-Pearson "
                    "upper bound of the failure rate over plants drawn like these: with 99% confidence, no more than that "
                    "share of such rigs breaks the bound.\n\n",
                    kPaperBound_rad);
  Table bt;
  bt.header = {"controller", "failing plants", "failure rate", "99% upper bound", "failing plants (replay with --plant)"};
  for (const BoundRate& b : s.bound) {
    std::string list;
    for (std::size_t i = 0; i < b.failing_plants.size(); ++i) list += fmt::format("{}{}", i ? ", " : "", b.failing_plants[i]);
    bt.rows.push_back({d.labels(b.controller), fmt::format("{} of {}", b.failing, b.plants),
                       fmt::format("{:.1f}%", b.plants ? 100.0 * static_cast<double>(b.failing) / static_cast<double>(b.plants) : 0.0),
                       fmt::format("{:.2f}%", 100 * b.upper99), list.empty() ? "none" : list});
  }
  md += MarkdownTable(bt) + "\n";
  return md;
}

// Each claim that metrics decide, over the plants.
std::string ClaimRatesTable(const SweepSummary& s) {
  std::string md;
  md += "Each claim that metrics decide, per plant (claims 2, 5, 6 and θ need the traces, which a sweep does not keep):\n\n";
  Table ct;
  ct.header = {"claim", "the paper says", "holds on", "tied (inside the noise floor)", "pass rate [95% Wilson]"};
  for (const ClaimRate& c : s.claims)
    ct.rows.push_back({c.id, c.text, fmt::format("{} of {}", c.passed, c.plants), fmt::format("{}", c.tied),
                       fmt::format("{:.0f}% [{:.0f}%, {:.0f}%]", c.plants ? 100.0 * c.passed / c.plants : 0.0, 100 * c.lo,
                                   100 * c.hi)});
  md += MarkdownTable(ct) + "\n";
  return md;
}

// What drives each family's M, and its worst plant with the command that replays it.
std::string DriversTable(const SweepData& d, const SweepSummary& s, const std::string& replay) {
  std::string md;
  md += "What drives each controller's M (max over the sets; Spearman's ρ with each drawn value, the three largest |ρ|), "
        "and its worst plant:\n\n";
  Table st;
  st.header = {"controller", "largest |ρ|", "worst plant", "replay"};
  for (const WorstPlant& w : s.worst) {
    std::string top;
    int n = 0;
    for (const Sensitivity& x : s.sensitivities)
      if (x.controller == w.controller && n++ < 3) top += fmt::format("{}`{}` {:+.2f}", top.empty() ? "" : ", ", x.parameter, x.rho);
    st.rows.push_back({d.labels(w.controller), top,
                       fmt::format("plant {}, Set {}: M = {}{}", w.plant, w.set, Sci(w.max),
                                   w.status == "ok" ? "" : " (" + w.status + ")"),
                       fmt::format("`{} --plant {} --set {} --controller {}`", replay, w.plant, w.set, w.controller)});
  }
  md += MarkdownTable(st) + "\n";
  return md;
}

// Each controller's three worst plants, with the drawn values of the parameters that drive its
// M most beside the population's medians.
std::string TailTable(const SweepData& d, const SweepSummary& s) {
  std::string md;
  std::vector<double> median(d.parameters.size());
  for (std::size_t j = 0; j < d.parameters.size(); ++j) {
    std::vector<double> v;
    for (std::size_t i = 0; i < d.plants.size(); ++i)
      if (d.Valid(i)) v.push_back(d.drawn[i][j]);
    median[j] = v.empty() ? 0.0 : Quantile(v, 0.5);
  }
  md += "The tails: each controller's three worst plants (M, max over the sets), with the drawn values of the three "
        "parameters that drive its M most, beside the population's median:\n\n";
  Table tt;
  tt.header = {"controller", "plant", "M (rad)", "limit cycle", "drawn value (median of the plants)"};
  for (const TailPlant& w : s.tail) {
    std::string values;
    int n = 0;
    for (const Sensitivity& x : s.sensitivities) {
      if (x.controller != w.controller || n++ >= 3) continue;
      const auto j = static_cast<std::size_t>(
          std::find(d.parameters.begin(), d.parameters.end(), x.parameter) - d.parameters.begin());
      values += fmt::format("{}`{}` = {:.3g} ({:.3g})", values.empty() ? "" : ", ", x.parameter.substr(x.parameter.find('.') + 1),
                            d.drawn[w.plant_index][j], median[j]);
    }
    tt.rows.push_back({d.labels(w.controller), fmt::format("{}", d.plants[w.plant_index]), Sci(w.max),
                       w.limit_cycle ? "yes" : "no", values});
  }
  md += MarkdownTable(tt) + "\n";
  return md;
}

// Figure: M per controller and set as box plots (5-25-50-75-95%), log scale.
// Every run beyond the whiskers is a point (diverged runs are not drawn: their M is not one).
void DrawMaxBoxPlot(const SweepData& d, const SweepSummary& s, const std::filesystem::path& figures_dir) {
  std::string csv = "x,p05,p25,p50,p75,p95,controller,set,outlier\n";
  std::string script = fmt::format(
      "set logscale y\nset ylabel 'max |e|  M (rad)'\nset boxwidth 0.6\nset style fill solid 0.5\n"
      "set title 'M across the plants: 5-25-50-75-95%, every run beyond as a point, the paper bound dashed'\n"
      "set key top left\nset arrow from graph 0, first {0:g} to graph 1, first {0:g} nohead dt 2 lw 1.5 lc rgb 'black'\n"
      "set label 'paper bound {0:.0e} rad' at graph 0.99, first {1:g} right font ',9'\nset xtics (",
      kPaperBound_rad, kPaperBound_rad * 1.15);
  const std::size_t nc = d.controllers.size();
  for (int set = 1; set <= kSets; ++set)
    script += fmt::format("{}'Set {}' {}", set > 1 ? ", " : "", set, (set - 1) * (nc + 1) + (nc - 1) / 2.0 + 1);
  script += fmt::format(")\nset xrange [0:{}]\nplot ", kSets * (nc + 1));
  for (std::size_t ci = 0; ci < nc; ++ci) {
    for (int set = 1; set <= kSets; ++set) {
      const SweepCell& c = s.cells[ci * kSets + static_cast<std::size_t>(set - 1)];  // controller-major
      if (c.runs == c.diverged) continue;  // no run to draw
      const auto x = (set - 1) * (nc + 1) + ci + 1;
      csv += fmt::format("{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{},{},NaN\n", x, c.max.p05, c.max.p25, c.max.p50,
                         c.max.p75, c.max.p95, d.controllers[ci], set);
      for (const SweepRun& r : d.runs)
        if (r.controller == ci && r.set == set && r.ok && (r.max > c.max.p95 || r.max < c.max.p05))
          csv += fmt::format("{},NaN,NaN,NaN,NaN,NaN,{},{},{:.6e}\n", x, d.controllers[ci], set, r.max);
    }
    script += fmt::format(
        "{}'sweep_max_box.csv' using (strcol(7) eq '{}' ? $1 : NaN):3:2:6:5 with candlesticks whiskerbars lc rgb '{}' title '{}', "
        "'' using (strcol(7) eq '{}' ? $1 : NaN):4:4:4:4 with candlesticks lc rgb 'black' notitle, "
        "'' using (strcol(7) eq '{}' ? $1 : NaN):9 with points pt 6 ps 0.6 lc rgb '{}' notitle",
        ci ? ", " : "", d.controllers[ci], ControllerColour(ci), d.labels(d.controllers[ci]), d.controllers[ci],
        d.controllers[ci], ControllerColour(ci));
  }
  Plot(figures_dir, "sweep_max_box", csv, script + "\n");
}

// Figure: claims' pass rates with their Wilson intervals.
void DrawClaimRates(const SweepSummary& s, const std::filesystem::path& figures_dir) {
  std::string ccsv = "i,rate,lo,hi,claim\n";
  std::string xt;
  for (std::size_t i = 0; i < s.claims.size(); ++i) {
    const ClaimRate& c = s.claims[i];
    ccsv += fmt::format("{},{:.6f},{:.6f},{:.6f},{}\n", i, c.plants ? 100.0 * c.passed / c.plants : 0.0, 100 * c.lo,
                        100 * c.hi, c.id);
    xt += fmt::format("{}'claim {}' {}", i ? ", " : "", c.id, i);
  }
  Plot(figures_dir, "sweep_claims", ccsv,
       fmt::format("set yrange [0:105]\nset ylabel 'plants on which it holds (%)'\nset xrange [-0.6:{}]\nset xtics ({})\n"
                   "set boxwidth 0.6\nset style fill solid 0.5\nset title 'Claims across {} plants, 95% Wilson intervals'\n"
                   "plot 'sweep_claims.csv' using 1:2 with boxes lc rgb '#1f77b4' notitle, '' using 1:2:3:4 with "
                   "yerrorbars lc rgb 'black' pt 0 notitle\n",
                   static_cast<double>(s.claims.size()) - 0.4, xt, s.plants));
}

// The |ρ| that differs from 0 at the 5% level over the valid plants: for one parameter, and
// for any of them at once (Bonferroni).
struct SignificantRho {
  std::size_t valid_plants;
  double per_parameter, bonferroni;
};

SignificantRho SignificantRhoOf(const SweepData& d) {
  std::size_t n_valid = 0;
  for (std::size_t i = 0; i < d.plants.size(); ++i) n_valid += d.Valid(i);
  return {n_valid, SpearmanThreshold(n_valid), SpearmanThreshold(n_valid, 0.05, d.parameters.size())};
}

// Figure: sensitivities, ρ of every parameter for every controller.
void DrawSensitivities(const SweepData& d, const SweepSummary& s, const SignificantRho& rho,
                       const std::filesystem::path& figures_dir) {
  const std::size_t nc = d.controllers.size();
  std::string scsv = "parameter";
  for (const auto& c : d.controllers) scsv += fmt::format(",{}", d.labels(c));
  scsv += "\n";
  for (const std::string& p : d.parameters) {
    scsv += p.substr(p.find('.') + 1);  // "plant." is every key's
    for (const auto& c : d.controllers)
      for (const Sensitivity& x : s.sensitivities)
        if (x.controller == c && x.parameter == p) scsv += fmt::format(",{:.4f}", x.rho);
    scsv += "\n";
  }
  std::string plot = fmt::format(
      "set style data histogram\nset style histogram clustered gap 1\nset style fill solid 0.7\n"
      "set yrange [-1:1]\nset ylabel \"Spearman rho with M (max over the sets)\"\nset xtics rotate by -40 "
      "left font ',8'\nset bmargin 12\nset rmargin 14\nset key outside top center horizontal\n"
      "set title 'What drives M: |rho| beyond the dashed lines is significant at 5% (dotted grey: one parameter; dashed black: all {0})'\n"
      "set arrow from graph 0, first {1:g} to graph 1, first {1:g} nohead dt 3 lc rgb 'gray40'\n"
      "set arrow from graph 0, first {2:g} to graph 1, first {2:g} nohead dt 3 lc rgb 'gray40'\n"
      "set arrow from graph 0, first {3:g} to graph 1, first {3:g} nohead dt 2 lw 2 lc rgb 'black'\n"
      "set arrow from graph 0, first {4:g} to graph 1, first {4:g} nohead dt 2 lw 2 lc rgb 'black'\nplot ",
      d.parameters.size(), rho.per_parameter, -rho.per_parameter, rho.bonferroni, -rho.bonferroni);
  for (std::size_t ci = 0; ci < nc; ++ci)
    plot += fmt::format("{}'sweep_sensitivity.csv' using {}:xtic(1) lc rgb '{}' title columnhead", ci ? ", " : "", ci + 2,
                        ControllerColour(ci));
  Plot(figures_dir, "sweep_sensitivity", scsv, plot + "\n");
}

}  // namespace

std::string SweepSection(const SweepData& d, const SweepSummary& s, const std::filesystem::path& figures_dir,
                         const std::string& replay) {
  std::string md;
  std::size_t refused = 0;
  for (const auto& id : d.identification) refused += id == "refused";
  md += fmt::format(
      "{} plants, each drawn from the ranges of {} parameters (`{}/ranges.toml`, each range with its source), each "
      "through the whole pipeline: identification on that plant, its seed, every controller on Sets 1-4. The "
      "controllers' model and gains stay nominal, as on a fleet of machines; no plant is retuned for. "
      "Identification refused on {} plants (those start from the config's θ̂(0)); {} drawn plants were refused by "
      "the config's checks and not run (`plants.csv` says why). Files, in `{}/`: `plants.csv` (every drawn value), `runs.csv` "
      "(every run), `summary.csv`, `claims.csv`, `sensitivities.csv`. `claims.csv` is the sweep's own count, with "
      "strict comparisons (`hydroarc sweep` has no noise floor): a comparison the tables here call a tie counts "
      "there as a pass or a fail, so its counts may differ from the pass rates below.\n\n",
      s.plants, d.parameters.size(), d.dir.filename().string(), refused, s.invalid, d.dir.filename().string());

  md += CellsTable(d, s);
  md += LimitCyclesTable(d, replay);
  md += BoundTable(d, s);
  md += ClaimRatesTable(s);
  md += DriversTable(d, s, replay);
  md += TailTable(d, s);

  DrawMaxBoxPlot(d, s, figures_dir);
  DrawClaimRates(s, figures_dir);
  const SignificantRho rho = SignificantRhoOf(d);
  DrawSensitivities(d, s, rho, figures_dir);

  md += fmt::format(
      "![M across the plants](figures/sweep_max_box.png)\n\n![The claims' pass rates](figures/sweep_claims.png)\n\n"
      "![What drives M](figures/sweep_sensitivity.png)\n\nOver {} plants a Spearman |ρ| above {:.2f} differs from 0 at "
      "the 5% level for one parameter, above {:.2f} for any of the {} at once (Bonferroni); a smaller ρ is not evidence "
      "that the parameter matters.\n\n",
      rho.valid_plants, rho.per_parameter, rho.bonferroni, d.parameters.size());
  return md;
}

}  // namespace hydroarc::reports

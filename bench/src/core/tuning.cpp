#include "hydroarc/bench/core/tuning.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/runner.hpp"

namespace hydroarc {

void SetTuningGains(StudyConfig& c, const std::string& table, const std::vector<std::string>& keys,
                    const std::vector<double>& gains) {
  for (std::size_t i = 0; i < keys.size(); ++i) {
    FieldFinder finder("controllers." + table + "." + keys[i]);
    c.visit(finder);
    if (!finder.number()) throw std::logic_error("tuning key " + keys[i] + " is not a real number");
    *finder.number() = gains[i];
  }
}

double TuningGain(const StudyConfig& config, const std::string& table, const std::string& key) {
  StudyConfig c = config;  // FieldFinder visits a mutable config
  FieldFinder finder("controllers." + table + "." + key);
  c.visit(finder);
  if (!finder.number()) throw std::logic_error("tuning key " + key + " is not a real number");
  return *finder.number();
}


const ControllerEntry& TunableController(const std::string& controller) {
  const ControllerEntry* entry = &ControllerNamed(controller);
  std::vector<std::string> tunable;
  for (const auto& e : Registry())
    if (!e.tuning.empty()) tunable.push_back(e.name);
  if (entry->tuning.empty())
    throw std::invalid_argument(fmt::format("controller '{}' declares no tuning grid (tunable: {}{})", controller,
                                            fmt::join(tunable, ", "),
                                            entry->table.empty() ? "" : "; it reads [controllers." + entry->table + "]"));
  return *entry;
}

std::vector<std::vector<double>> GridPoints(const ControllerEntry& entry) {
  // An odometer over the axes, first axis outermost.
  std::vector<std::vector<double>> points;
  std::vector<std::size_t> at(entry.tuning.size(), 0);
  for (bool more = !at.empty(); more;) {
    std::vector<double> gains;
    for (std::size_t i = 0; i < at.size(); ++i) gains.push_back(entry.tuning[i].values[at[i]]);
    points.push_back(std::move(gains));
    more = false;
    for (std::size_t i = at.size(); i-- > 0;) {
      if (++at[i] < entry.tuning[i].values.size()) { more = true; break; }
      at[i] = 0;
    }
  }
  return points;
}

TuningResult TuneController(const StudyConfig& config, const std::string& controller, unsigned threads) {
  const ControllerEntry* entry = &TunableController(controller);
  TuningResult r;
  r.controller = controller;
  r.table = entry->table;
  for (const auto& axis : entry->tuning) r.keys.push_back(axis.key);
  for (std::vector<double>& gains : GridPoints(*entry)) r.candidates.push_back({std::move(gains)});

  ParallelFor(r.candidates.size(), threads, [&](std::size_t j) {
      TuningCandidate& cand = r.candidates[j];
      StudyConfig nominal = config;
      SetTuningGains(nominal, r.table, r.keys, cand.gains);
      StudyConfig doubled = nominal;  // the same gains on a rig whose valve flows twice as much
      doubled.plant.valve.rated_flow_m3_s *= kValveGainMargin;
      for (const StudyConfig* c : {&nominal, &doubled}) {
        // A plant not run because the candidate diverged before costs +inf too (not 0).
        double cost = cand.diverged ? std::numeric_limits<double>::infinity() : 0.0;
        for (int set = 1; set <= kNumSets && !cand.diverged; ++set) {
          const RunResult run = RunClosedLoop(*c, set, controller, false);
          cand.diverged = cand.diverged || run.divergence.diverged;
          cost += run.metrics.mu_rad + run.metrics.sigma_rad + run.metrics.max_rad;
        }
        (c == &nominal ? cand.cost_nominal : cand.cost_margin) = cost;
      }
      cand.cost = std::max(cand.cost_nominal, cand.cost_margin);
      if (cand.diverged || !std::isfinite(cand.cost)) cand.cost = std::numeric_limits<double>::infinity();
  });

  r.best = r.candidates.front();
  for (const auto& c : r.candidates)
    if (c.cost < r.best.cost) r.best = c;  // first of equals: deterministic
  return r;
}

void ApplyTuning(const TuningResult& r, StudyConfig& config) { SetTuningGains(config, r.table, r.keys, r.best.gains); }

}  // namespace hydroarc

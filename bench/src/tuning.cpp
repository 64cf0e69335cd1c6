#include "hydroarc/bench/tuning.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "hydroarc/bench/config_io.hpp"
#include "hydroarc/bench/runner.hpp"

namespace hydroarc {

namespace {

// Sets the candidate's gains by their keys, through the same finder as the config's overrides.
void SetGains(StudyConfig& c, const TuningResult& r, const std::vector<double>& gains) {
  for (std::size_t i = 0; i < r.keys.size(); ++i) {
    FieldFinder finder("controllers." + r.table + "." + r.keys[i]);
    c.visit(finder);
    if (!finder.number()) throw std::logic_error("tuning key " + r.keys[i] + " is not a real number");
    *finder.number() = gains[i];
  }
}

}  // namespace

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

TuningResult TuneController(const StudyConfig& config, const std::string& controller, unsigned threads) {
  const ControllerEntry* entry = &TunableController(controller);
  TuningResult r;
  r.controller = controller;
  r.table = entry->table;
  for (const auto& axis : entry->tuning) r.keys.push_back(axis.key);
  // The grid's points, first axis outermost (an odometer over the axes).
  std::vector<std::size_t> at(entry->tuning.size(), 0);
  for (bool more = true; more;) {
    TuningCandidate cand;
    for (std::size_t i = 0; i < at.size(); ++i) cand.gains.push_back(entry->tuning[i].values[at[i]]);
    r.candidates.push_back(std::move(cand));
    more = false;
    for (std::size_t i = at.size(); i-- > 0;) {
      if (++at[i] < entry->tuning[i].values.size()) { more = true; break; }
      at[i] = 0;
    }
  }

  ParallelFor(r.candidates.size(), threads, [&](std::size_t j) {
      TuningCandidate& cand = r.candidates[j];
      StudyConfig nominal = config;
      SetGains(nominal, r, cand.gains);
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

void ApplyTuning(const TuningResult& r, StudyConfig& config) { SetGains(config, r, r.best.gains); }

}  // namespace hydroarc

#include "hydroarc/bench/tuning.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "hydroarc/bench/runner.hpp"

namespace hydroarc {

namespace {

struct Grid {
  std::vector<double> kp, ti, td;
};

// Each family gets a grid of about 220-240 candidates that contains the paper's values
// (where they are usable) and spans about two decades around them. The optimum must lie
// inside its grid (a best value on an edge means the grid is to be widened).
Grid GridFor(const std::string& controller) {
  if (controller == "arc")  // k1, k2s1, k3s1 (1/s); the paper's 80, 60, 60 are on the grid
    return {{80, 120, 160, 200, 240, 320}, {15, 30, 60, 100, 150, 250, 400, 600}, {30, 60, 100, 200, 400}};
  if (controller == "pid")  // Kp1 (V/rad), Ti1, Td1 (s)
    return {{10, 20, 40, 70, 100, 150, 200}, {0.003, 0.005, 0.01, 0.02, 0.05, 0.1, 0.3, 1.2}, {0, 0.003, 0.01, 0.03}};
  if (controller == "ffpid")  // Kp2 (m^2/(s rad)), Ti2, Td2 (s); the paper's 0.005, 2.4, 0.006 are on it
    return {{0.005, 0.01, 0.02, 0.04, 0.06, 0.08, 0.1}, {0.003, 0.005, 0.01, 0.02, 0.05, 0.1, 0.3, 2.4}, {0, 0.003, 0.006, 0.03}};
  throw std::invalid_argument("tuning is defined for 'arc' (which DRC shares), 'pid' and 'ffpid'");
}

void SetGains(StudyConfig& c, const std::string& controller, const TuningCandidate& g) {
  if (controller == "arc") {
    c.controllers.arc.k1 = g.kp;
    c.controllers.arc.k2s1 = g.ti;
    c.controllers.arc.k3s1 = g.td;
  } else if (controller == "pid") {
    c.controllers.pid.kp_V_rad = g.kp;
    c.controllers.pid.ti_s = g.ti;
    c.controllers.pid.td_s = g.td;
  } else {
    c.controllers.ffpid.kp_m2_s_rad = g.kp;
    c.controllers.ffpid.ti_s = g.ti;
    c.controllers.ffpid.td_s = g.td;
  }
}

}  // namespace

TuningResult TuneBaseline(const StudyConfig& config, const std::string& controller, unsigned threads) {
  const Grid grid = GridFor(controller);
  TuningResult r;
  r.controller = controller;
  for (double kp : grid.kp)
    for (double ti : grid.ti)
      for (double td : grid.td) r.candidates.push_back({kp, ti, td});

  ParallelFor(r.candidates.size(), threads, [&](std::size_t j) {
      TuningCandidate& cand = r.candidates[j];
      StudyConfig nominal = config;
      SetGains(nominal, controller, cand);
      StudyConfig doubled = nominal;  // the same gains on a rig whose valve flows twice as much
      doubled.plant.valve.rated_flow_m3_s *= kValveGainMargin;
      for (const StudyConfig* c : {&nominal, &doubled}) {
        double cost = 0;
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

void ApplyTuning(const TuningResult& r, StudyConfig& config) { SetGains(config, r.controller, r.best); }

}  // namespace hydroarc

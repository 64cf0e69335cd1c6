#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/command.hpp"
#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/identify.hpp"

namespace hydroarc::cli {

std::vector<std::unique_ptr<Command>> MakeCommands() {
  std::vector<std::unique_ptr<Command>> c;
  c.push_back(MakeConfigCommand());
  c.push_back(MakeSimulateCommand());
  c.push_back(MakeRunCommand());
  c.push_back(MakeSweepCommand());
  c.push_back(MakeSweepMergeCommand());
  c.push_back(MakeStudyCommand());
  c.push_back(MakeIdentifyCommand());
  c.push_back(MakeTuneCommand());
  c.push_back(MakeReproduceCommand());
  return c;
}

void SeedOptions::Declare(CLI::App* app, const std::string& identified_help, const std::string& no_identify_help) {
  app->add_option("--identified", identified, identified_help)->check(CLI::ExistingFile);
  app->add_flag("--no-identify", no_identify, no_identify_help);
}

void SeedOptions::Apply(StudyConfig& cfg) const {
  const bool from_identification = cfg.model.valve_overlap_from == "identification";
  if (!identified.empty()) {
    const double data_sheet = cfg.model.valve_overlap;
    ApplyOverlay(cfg, identified);
    if (from_identification && cfg.model.dead_band_inverse && cfg.model.valve_overlap == data_sheet)
      fmt::print(stderr, "note: {} sets no [model] valve_overlap (written by `identify --out` only where the config asks "
                         "for the identified overlap): the dead-band inverse keeps o = {:.3f} %\n",
                 identified, 100 * data_sheet);
  } else if (!no_identify) {
    const Seed seed = SeedFromIdentification(cfg);
    ApplySeed(cfg, seed);
    if (seed.identified) {
      fmt::print("identified (OLS, Posture B): J = {:.4f} kg m^2, D_f = {:.3f} N m s/rad, f = {:.3f} N m\n",
                 seed.identified->ols.J, seed.identified->ols.D, seed.identified->ols.f);
      if (from_identification)
        fmt::print("identified valve overlap: {}; the dead-band inverse's o = {:.3f} %\n",
                   seed.identified->valve ? fmt::format("{:.3f} %", 100 * seed.identified->valve->overlap)
                                          : "refused (" + seed.identified->valve_refused + ")",
                   100 * cfg.model.valve_overlap);
    } else
      fmt::print("identification refused ({}); θ̂(0) from the config: [{:.4g}]\n", seed.refused,
                 fmt::join(seed.theta0, ", "));
  }
}

void PrintMetricsHeader() {
  fmt::print("{:<4} {:<5} {:<3} {:<6} {:>11} {:>11} {:>11} {:>11}  {}\n", "set", "traj", "pos", "ctrl", "mu_rad",
             "max_rad", "sigma_rad", "rms_rad", "status");
}

void PrintMetricsRow(const RunResult& r) {
  const ExperimentSet& s = SetById(r.set);
  fmt::print("{:<4} {:<5} {:<3} {:<6} {:>11.3e} {:>11.3e} {:>11.3e} {:>11.3e}  {}\n", r.set, s.trajectory,
             PostureName(s.posture), r.controller, r.metrics.mu_rad, r.metrics.max_rad, r.metrics.sigma_rad,
             r.metrics.rms_rad,
             r.divergence.diverged ? fmt::format("DIVERGED at {:.3f} s: {}", r.divergence.time_s, r.divergence.reason)
             : r.oscillation.limit_cycle
                 ? fmt::format("LIMIT CYCLE at {:.1f} Hz, {:.2e} rad", r.oscillation.frequency_Hz, r.oscillation.amplitude_rad)
                 : "ok");
}

}  // namespace hydroarc::cli

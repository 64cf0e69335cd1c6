// hydroarc: the command line. Each subcommand is a thin layer over the libraries; every
// error ends in one clear message ("hydroarc: error: ...") and a non-zero exit.

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "hydroarc/bench/config_io.hpp"
#include "hydroarc/bench/files.hpp"
#include "hydroarc/bench/identify.hpp"
#include "hydroarc/bench/outputs.hpp"
#include "hydroarc/bench/population_tuning.hpp"
#include "hydroarc/bench/reproduce.hpp"
#include "hydroarc/bench/runner.hpp"
#include "hydroarc/bench/study_config.hpp"
#include "hydroarc/bench/sweep.hpp"
#include "sweep_cli.hpp"
#include "hydroarc/bench/tuning.hpp"

namespace hydroarc {
int RunCommandLine(int argc, char** argv);
}

namespace {

using namespace hydroarc;

Posture ParsePosture(const std::string& s) {
  if (s == "A" || s == "a") return Posture::A;
  if (s == "B" || s == "b") return Posture::B;
  throw std::invalid_argument(fmt::format("--posture: '{}' is not A or B", s));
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

}  // namespace

int hydroarc::RunCommandLine(int argc, char** argv) {
  CLI::App app{"hydroarc: the emulated hydraulic swing joint of Xia et al. (2022), its controllers and the study"};
  app.require_subcommand(1);
  std::string config_path;

  auto* config = app.add_subcommand("config", "print the full effective configuration (TOML)");
  config->add_option("--config", config_path, "TOML file overriding any subset of the defaults")->check(CLI::ExistingFile);
  bool markdown = false;
  config->add_flag("--markdown", markdown, "print the parameter table (markdown) instead");

  auto* simulate = app.add_subcommand("simulate", "open loop: drive the plant with a voltage CSV (t_s,u_V)");
  std::string input, out, posture = "B";
  double q0 = 0.0;
  simulate->add_option("--input", input, "CSV with header t_s,u_V")->required()->check(CLI::ExistingFile);
  simulate->add_option("--posture", posture, "posture of the arm: A or B")->check(CLI::IsMember({"A", "B", "a", "b"}));
  simulate->add_option("--config", config_path, "TOML config")->check(CLI::ExistingFile);
  simulate->add_option("--initial-angle", q0, "initial joint angle, rad");
  simulate->add_option("--out", out, "output CSV, one row per sample")->required();

  auto* run = app.add_subcommand("run", "closed loop: one controller on one set, prints its metrics");
  int set = 0;
  std::string controller;
  run->add_option("--set", set, "experiment set 1..4 (1: P2P/A, 2: P2P/B, 3: sine/A, 4: sine/B)")
      ->required()->transform(IntegerIn(1, 4));
  run->add_option("--controller", controller, "controller name: " + ControllerNames() + " or a plug-in's")->required();
  run->add_option("--config", config_path, "TOML config")->check(CLI::ExistingFile);
  run->add_option("--out", out, "write the trace CSV here");
  std::string identified;
  bool no_identify = false;
  run->add_option("--identified", identified, "θ̂(0) overlay written by 'hydroarc identify' (default: identify first)")
      ->check(CLI::ExistingFile);
  run->add_flag("--no-identify", no_identify, "use the config's θ̂(0) as it is (the paper's values by default)");

  unsigned threads = 0;
  std::string replay_sweep;
  std::size_t replay_plant = 0;
  auto* from_sweep = run->add_option("--sweep", replay_sweep, "replay a run of this sweep directory (with --plant)")
                         ->check(CLI::ExistingDirectory);
  run->add_option("--plant", replay_plant, "plant K of the sweep")->transform(CountRange())->needs(from_sweep);
  from_sweep->excludes("--config")->excludes("--identified")->excludes("--no-identify");

  auto* sweep = app.add_subcommand("sweep", "the pipeline on N plants drawn from a ranges file: plants.csv, runs.csv, summary");
  SweepArgs sweep_args;
  AddSweepOptions(sweep, sweep_args, true);

  auto* merge = app.add_subcommand("sweep-merge", "join the shards of one sweep into the files an unsharded run writes");
  std::vector<std::string> parts;
  std::string merge_out;
  merge->add_option("parts", parts, "the parts' directories")->required()->check(CLI::ExistingDirectory);
  merge->add_option("--out", merge_out, "output directory")->required();

  auto* study = app.add_subcommand("study", "every controller on Sets 1-4: metrics.csv and one trace per run");
  std::string out_dir = "results/study";
  study->add_option("--out", out_dir, "output directory");
  std::string study_traces = "npy";
  study->add_option("--traces", study_traces,
                    "npy: one NumPy trace per run (the default, ~75 MB, np.load); csv: the same as CSV text (~57 MB, "
                    "for a spreadsheet; 3x slower); none: metrics.csv only")
      ->check(CLI::IsMember({"npy", "csv", "none"}));
  study->add_option("--config", config_path, "TOML config")->check(CLI::ExistingFile);
  study->add_option("--threads", threads, "worker threads (0: all cores)")->transform(ThreadsRange());
  study->add_option("--identified", identified, "θ̂(0) overlay written by 'hydroarc identify' (default: identify first)")
      ->check(CLI::ExistingFile);
  study->add_flag("--no-identify", no_identify, "use the config's θ̂(0) as it is (the paper's values by default)");

  auto* identify = app.add_subcommand("identify", "identification of J, D_f, f: excitation (or a record), OLS and Ceres");
  std::string method = "ols", record_in, record_out, identified_out;
  identify->add_option("--method", method,
                       "which fit seeds θ̂(0): ols (filtered OLS with pre-sliding, a constant load and a spring, the default), "
                       "paper (the paper's three columns) or ceres")
      ->check(CLI::IsMember({"ols", "paper", "ceres"}));
  identify->add_option("--input", record_in, "fit this record (t_s,u_V,q_meas_rad,p1_meas_Pa,p2_meas_Pa) instead")
      ->check(CLI::ExistingFile);
  identify->add_option("--record-out", record_out, "write the excitation record here");
  identify->add_option("--out", identified_out, "write θ̂(0) as a TOML overlay for --identified");
  identify->add_option("--config", config_path, "TOML config")->check(CLI::ExistingFile);

  auto* tune = app.add_subcommand("tune", "grid-search the gains a controller's registry entry declares, over Sets 1-4");
  std::string tune_controller;
  tune->add_option("--controller", tune_controller, "a controller that declares a grid (built in: arc, shared by drc; pid; ffpid)")
      ->required();
  tune->add_option("--config", config_path, "TOML config")->check(CLI::ExistingFile);
  tune->add_option("--threads", threads, "worker threads (0: all cores)")->transform(ThreadsRange());
  tune->add_option("--identified", identified, "θ̂(0) overlay (default: identify first, as the study does)")
      ->check(CLI::ExistingFile);
  tune->add_flag("--no-identify", no_identify, "use the config's θ̂(0) as it is");
  PopulationTuningSpec population;
  std::string tune_out;
  bool tune_quiet = false;
  auto* tune_population =
      tune->add_option("--population", population.population,
                       "tune over N training plants drawn from the ranges (plants 0..N-1 of --seed, as hydroarc sweep "
                       "draws them) with a robust objective; without it, the grid on the nominal plant")
          ->transform(PopulationRange());
  tune->add_option("--seed", population.seed, "the training plants' seed")->transform(SeedRange())->needs(tune_population);
  tune->add_option("--method", population.method,
                   "cmaes (pagmo2's CMA-ES), sbplx (NLopt's local Subplex from the config's gains) or grid")
      ->check(CLI::IsMember({"cmaes", "sbplx", "grid"}))
      ->needs(tune_population);
  tune->add_option("--budget", population.budget,
                   fmt::format("objective evaluations for cmaes, in whole generations (default {})", kDefaultBudget))
      ->transform(CountRange())
      ->needs(tune_population);
  tune->add_option("--ranges", population.ranges_path, "the ranges file (default: the shipped sweep_ranges.toml)")
      ->check(CLI::ExistingFile)
      ->needs(tune_population);
  tune->add_option("--out", tune_out, "write gains.toml, search.csv, plants.csv and convergence.png/.svg here")
      ->needs(tune_population);
  tune->add_flag("--quiet", tune_quiet, "no progress lines")->needs(tune_population);

  auto* reproduce = app.add_subcommand("reproduce", "the whole study: identify, both studies, report, claims");
  std::string reproduce_out = "results";
  bool check = false;
  reproduce->add_option("--out", reproduce_out, "output directory (REPORT.md, figures/, study/, ...)");
  reproduce->add_option("--config", config_path, "TOML config")->check(CLI::ExistingFile);
  reproduce->add_option("--threads", threads, "worker threads (0: all cores)")->transform(ThreadsRange());
  reproduce->add_flag("--check", check, "exit non-zero when a gating claim of the paper fails");
  std::size_t reproduce_plants = 64;
  reproduce->add_option("--sweep-plants", reproduce_plants, "plants of the report's sweep (0: none)")->transform(CountRange());

  // Plug-ins for every subcommand that makes controllers (the sweep's own option is in sweep_cli.hpp).
  std::vector<std::string> plugins;
  for (CLI::App* sub : {config, simulate, run, merge, study, identify, tune, reproduce}) AddPluginOption(sub, plugins);

  // CLI11 answers a mistyped subcommand with "A subcommand is required": name it, and the known ones.
  std::vector<std::string> known;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) known.push_back(sub->get_name());
  const bool none = argc < 2, unknown = !none && argv[1][0] != '-' &&
                                        std::find(known.begin(), known.end(), std::string(argv[1])) == known.end();
  if (none || unknown) {
    fmt::print(stderr, "hydroarc: error: {} (known: {}; --help for more)\n",
               none ? std::string("a subcommand is required") : fmt::format("unknown subcommand '{}'", argv[1]),
               fmt::join(known, ", "));
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);  // prints the help, or the option and the reason
    return status == 0 ? 0 : 2;      // bad input exits 2 like every other refusal (CLI11's codes are 100+)
  }

  try {
    // The outputs before any work: a target that is not a file (a device, a FIFO) is refused,
    // and so is a directory another hydroarc is writing (sweep and sweep-merge hold theirs).
    for (const std::string* file : {&out, &record_out, &identified_out})
      if (!file->empty()) CheckOutputFile(*file);
    std::optional<OutputLock> held;
    if (study->parsed()) held.emplace(out_dir);
    if (reproduce->parsed()) held.emplace(reproduce_out);
    if (tune->parsed() && !tune_out.empty()) held.emplace(tune_out);
    LoadPlugins(plugins);  // before any config is read: a config may set a plug-in's table
    if (reproduce->parsed()) return Reproduce(config_path, reproduce_out, check, threads, reproduce_plants);
    if (sweep->parsed()) {
      const Shard shard = ParseShard(sweep_args.shard);  // all input checked before anything is written
      const SweepSpec spec = SweepSpecOf(sweep_args);
      const std::size_t n = RunSweep(spec, {sweep_args.threads, shard, !sweep_args.quiet}, sweep_args.out);
      fmt::print("wrote {} plants x {} runs to {}/{}\n", n, kNumSets * spec.controllers.size(), sweep_args.out,
                 shard.count > 1 ? " (a part: join with sweep-merge)" : "");
      return 0;
    }
    if (merge->parsed()) {
      MergeSweeps({parts.begin(), parts.end()}, merge_out);
      fmt::print("merged {} parts into {}/\n", parts.size(), merge_out);
      return 0;
    }
    if (run->parsed() && !replay_sweep.empty()) {
      if (const std::string built = ReadSweepSpec(replay_sweep).built; built != BuildId())
        fmt::print(stderr, "hydroarc: note: the sweep was run by build '{}', this is '{}': the replay may differ in the "
                           "last bits\n", built, BuildId());
      const RunResult r = ReplaySweepRun(replay_sweep, replay_plant, set, controller, !out.empty());
      PrintMetricsHeader();
      PrintMetricsRow(r);
      if (!out.empty()) WriteTraceCsv(out, r);
      return r.divergence.diverged ? 3 : 0;
    }
    StudyConfig cfg = LoadStudyConfig(config_path);
    // θ̂(0) for run and study: an --identified overlay, or a fresh identification.
    auto seed = [&] {
      if (!identified.empty()) {
        ApplyOverlay(cfg, identified);
      } else if (!no_identify) {
        const Seed seed = SeedFromIdentification(cfg);
        SeedControllers(cfg.controllers, {seed.theta0});
        if (seed.identified)
          fmt::print("identified (OLS, Posture B): J = {:.4f} kg m^2, D_f = {:.3f} N m s/rad, f = {:.3f} N m\n",
                     seed.identified->ols.J, seed.identified->ols.D, seed.identified->ols.f);
        else
          fmt::print("identification refused ({}); θ̂(0) from the config: [{:.4g}]\n", seed.refused,
                     fmt::join(seed.theta0, ", "));
      }
    };
    if (config->parsed()) {
      StudyConfig c = cfg;
      if (markdown) {
        std::cout << "| key | value | unit | range | meaning | source |\n|---|---|---|---|---|---|\n";
        MarkdownWriter w(std::cout);
        c.visit(w);
      } else {
        std::cout << "# hydroarc effective configuration" << (config_path.empty() ? " (defaults)" : " of " + config_path)
                  << "\n# every key is optional in a --config file; units in brackets; pressures absolute\n"
                  << ToToml(c);
      }
      return 0;
    }
    if (simulate->parsed()) {
      const auto volts = ReadVoltageCsv(input, cfg.plant.sampling.period_s);
      const OpenLoopResult r = RunOpenLoop(cfg.plant, ParsePosture(posture), volts, q0);
      WriteOpenLoopCsv(out, r);
      fmt::print("wrote {} samples to {}\n", r.rows.size(), out);
      if (r.divergence.diverged) {
        fmt::print(stderr, "hydroarc: simulation stopped at {:.3f} s: {}\n", r.divergence.time_s, r.divergence.reason);
        return 3;
      }
      return 0;
    }
    if (identify->parsed()) {
      std::optional<IdentificationRecord> record;
      if (!record_in.empty()) record = ReadRecordCsv(record_in);
      if (!record_out.empty()) {
        record = RunExcitation(cfg.plant, cfg.identification, Posture::B);
        WriteRecordCsv(record_out, *record);
      }
      const IdentificationSummary id = Identify(cfg, record, method);
      std::cout << IdentificationTable(id);
      if (!identified_out.empty()) {
        WriteFileAtomically(identified_out, [&](std::ostream& os) { os << IdentifiedToml(id); });
        fmt::print("wrote {}\n", identified_out);
      }
      return 0;
    }
    if (run->parsed()) {
      CheckControllersOf(cfg, {controller});
      seed();
      const RunResult r = RunClosedLoop(cfg, set, controller, !out.empty());
      PrintMetricsHeader();
      PrintMetricsRow(r);
      if (!out.empty()) WriteTraceCsv(out, r);
      return r.divergence.diverged ? 3 : 0;
    }
    if (tune->parsed() && tune_population->count() > 0) {
      population.controller = tune_controller;
      CheckPopulationTuning(cfg, population);  // before any second is spent
      seed();
      const PopulationTuningResult t = TuneOverPopulation(cfg, population, threads, !tune_quiet);
      std::string best;
      for (std::size_t i = 0; i < t.keys.size(); ++i)
        best += fmt::format("{}{} = {:.5g}", i ? ", " : "", t.keys[i], t.best.gains[i]);
      fmt::print("best {} ([controllers.{}]) of {} evaluations over {} training plants: {}\n"
                 "robust cost {:.5g} rad (CVaR 0.9 {:.5g}, median plant {:.5g}, {} failing), nominal plant {:.5g} rad\n",
                 t.spec.controller, t.table, t.log.size(), t.plants.size(), best, t.best.robust_cost, t.best.tail_cost,
                 t.best.median_cost, t.best.failures, t.best.nominal_cost);
      if (!tune_out.empty()) {
        std::string command = "hydroarc";
        for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
        WritePopulationTuning(t, tune_out, command);
        fmt::print("wrote {}/gains.toml, search.csv, plants.csv, convergence.png\n", tune_out);
      }
      return 0;
    }
    if (tune->parsed()) {
      TunableController(tune_controller);  // before the identification's seconds
      seed();
      const TuningResult t = TuneController(cfg, tune_controller, threads);
      std::string head;
      for (const auto& k : t.keys) head += fmt::format("{:>12} ", k);
      fmt::print("{}{:>12} {:>12} {:>12}\n", head, "cost_rad", "nominal_rad", "margin_rad");
      for (const auto& c : t.candidates)
        fmt::print("{:>12.4g} {:>12.5g} {:>12.5g} {:>12.5g}\n", fmt::join(c.gains, " "), c.cost, c.cost_nominal,
                   c.cost_margin);
      std::string best;
      for (std::size_t i = 0; i < t.keys.size(); ++i)
        best += fmt::format("{}{} = {:.4g}", i ? ", " : "", t.keys[i], t.best.gains[i]);
      fmt::print("best {} ([controllers.{}]): {}, cost Σ(μ+σ+M) = {:.5g} rad\n", t.controller, t.table, best,
                 t.best.cost);
      return 0;
    }
    if (study->parsed()) {
      seed();
      const bool traces = study_traces != "none";
      const auto runs = RunStudy(cfg, ControllerNameList(), traces, threads);
      PrintMetricsHeader();
      for (const auto& r : runs) PrintMetricsRow(r);
      WriteStudyFiles(out_dir, runs, study_traces == "csv" ? TraceFormat::kCsv : TraceFormat::kNpy, threads);
      fmt::print("wrote {}/metrics.csv and {} traces\n", out_dir, traces ? runs.size() : 0);
      return 0;
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "hydroarc: error: {}\n", e.what());
    return 2;
  }
  return 0;
}

int main(int argc, char** argv) {
  const int status = hydroarc::RunCommandLine(argc, argv);
  // What went to standard output (a table, `config`'s TOML) is an output too: a full disk or a
  // closed pipe behind it fails the command instead of exiting 0 with the text lost.
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "hydroarc: error: cannot write to standard output: %s\n", std::strerror(errno));
    return 2;
  }
  return status;
}

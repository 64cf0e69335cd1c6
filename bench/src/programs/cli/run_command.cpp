// hydroarc run: one controller on one set, its metrics printed (and its trace written); or
// the replay of one run of a sweep.
#include <fmt/format.h>

#include "cli/command.hpp"
#include "cli/options.hpp"
#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/outputs.hpp"
#include "hydroarc/bench/population/sweep.hpp"

namespace hydroarc::cli {
namespace {

class RunCommand : public Command {
 public:
  CLI::App* Declare(CLI::App& app) override {
    CLI::App* sub = app.add_subcommand("run", "closed loop: one controller on one set, prints its metrics");
    sub->add_option("--set", set_, "experiment set 1..4 (1: P2P/A, 2: P2P/B, 3: sine/A, 4: sine/B)")
        ->required()->transform(IntegerIn(1, 4));
    sub->add_option("--controller", controller_, "controller name: " + ControllerNames() + " or a plug-in's")->required();
    AddConfigOption(sub, config_paths_, "TOML config");
    sub->add_option("--out", out_, "write the trace CSV here");
    seed_.Declare(sub, "θ̂(0) overlay written by 'hydroarc identify' (default: identify first)",
                  "use the config's θ̂(0) as it is (the paper's values by default)");
    auto* from_sweep = sub->add_option("--sweep", replay_sweep_, "replay a run of this sweep directory (with --plant)")
                           ->check(CLI::ExistingDirectory);
    auto* plant = sub->add_option("--plant", replay_plant_, "plant K of the sweep")->transform(CountRange())->needs(from_sweep);
    from_sweep->needs(plant);  // no silent plant 0
    from_sweep->excludes("--config")->excludes("--identified")->excludes("--no-identify");
    AddPluginOption(sub, plugins);
    return sub;
  }
  std::vector<std::string> OutputFiles() const override { return {out_}; }

  int Run(int, char**) override {
    RunResult r;
    if (!replay_sweep_.empty()) {
      if (const std::string built = ReadSweepSpec(replay_sweep_).built; built != BuildId())
        fmt::print(stderr, "hydroarc: note: the sweep was run by build '{}', this is '{}': the replay may differ in the "
                           "last bits\n", built, BuildId());
      r = ReplaySweepRun(replay_sweep_, replay_plant_, set_, controller_, !out_.empty());
    } else {
      StudyConfig cfg = LoadStudyConfig(config_paths_);
      CheckControllersOf(cfg, {controller_});
      seed_.Apply(cfg);
      r = RunClosedLoop(cfg, set_, controller_, !out_.empty());
    }
    PrintMetricsHeader();
    PrintMetricsRow(r);
    if (!out_.empty()) WriteTraceCsv(out_, r);
    return r.divergence.diverged ? 3 : 0;
  }

 private:
  int set_ = 0;
  std::string controller_, out_, replay_sweep_;
  std::vector<std::string> config_paths_;
  std::size_t replay_plant_ = 0;
  SeedOptions seed_;
};

}  // namespace

std::unique_ptr<Command> MakeRunCommand() { return std::make_unique<RunCommand>(); }

}  // namespace hydroarc::cli

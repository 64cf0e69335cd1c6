// hydroarc simulate: the open loop, the plant driven by a voltage sequence; every state and
// the sensors' readings per sample.
#include <fmt/format.h>

#include "cli/command.hpp"
#include "cli/options.hpp"
#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/files.hpp"
#include "hydroarc/bench/core/outputs.hpp"

namespace hydroarc::cli {
namespace {

Posture ParsePosture(const std::string& s) {
  if (s == "A" || s == "a") return Posture::A;
  if (s == "B" || s == "b") return Posture::B;
  throw std::invalid_argument(fmt::format("--posture: '{}' is not A or B", s));
}

class SimulateCommand : public Command {
 public:
  CLI::App* Declare(CLI::App& app) override {
    CLI::App* sub = app.add_subcommand("simulate", "open loop: drive the plant with a voltage CSV (t_s,u_V)");
    sub->add_option("--input", input_, "CSV with header t_s,u_V")->required()->check(CLI::ExistingFile);
    sub->add_option("--posture", posture_, "posture of the arm: A or B")->check(CLI::IsMember({"A", "B", "a", "b"}));
    AddConfigOption(sub, config_paths_, "TOML config");
    sub->add_option("--initial-angle", q0_rad_, "initial joint angle, rad");
    sub->add_option("--out", out_, "output CSV, one row per sample")->required();
    AddPluginOption(sub, plugins);
    return sub;
  }
  std::vector<std::string> OutputFiles() const override { return {out_}; }

  int Run(int, char**) override {
    const StudyConfig cfg = LoadStudyConfig(config_paths_);
    const auto volts = ReadVoltageCsv(input_, cfg.plant.sampling.period_s);
    const OpenLoopResult r = RunOpenLoop(cfg.plant, ParsePosture(posture_), volts, q0_rad_);
    WriteOpenLoopCsv(out_, r);
    fmt::print("wrote {} samples to {}\n", r.rows.size(), out_);
    if (r.divergence.diverged) {
      fmt::print(stderr, "hydroarc: simulation stopped at {:.3f} s: {}\n", r.divergence.time_s, r.divergence.reason);
      return 3;
    }
    return 0;
  }

 private:
  std::string input_, out_, posture_ = "B";
  std::vector<std::string> config_paths_;
  double q0_rad_ = 0.0;
};

}  // namespace

std::unique_ptr<Command> MakeSimulateCommand() { return std::make_unique<SimulateCommand>(); }

}  // namespace hydroarc::cli

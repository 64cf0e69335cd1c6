// hydroarc study: every controller on Sets 1-4, metrics.csv and one trace per run.
#include <fmt/format.h>

#include "cli/command.hpp"
#include "cli/options.hpp"
#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/outputs.hpp"

namespace hydroarc::cli {
namespace {

class StudyCommand : public Command {
 public:
  CLI::App* Declare(CLI::App& app) override {
    CLI::App* sub = app.add_subcommand("study", "every controller on Sets 1-4: metrics.csv and one trace per run");
    sub->add_option("--out", out_dir_, "output directory");
    sub->add_option("--traces", traces_,
                    "npy: one NumPy trace per run (the default study: 78 MB; np.load); csv: the same as CSV text (98 MB, "
                    "for a spreadsheet; the study takes about twice as long); none: metrics.csv only")
        ->check(CLI::IsMember({"npy", "csv", "none"}));
    AddConfigOption(sub, config_paths_, "TOML config");
    sub->add_option("--threads", threads_, "worker threads (0: all cores)")->transform(ThreadsRange());
    seed_.Declare(sub, "θ̂(0) overlay written by 'hydroarc identify' (default: identify first)",
                  "use the config's θ̂(0) as it is (the paper's values by default)");
    AddPluginOption(sub, plugins);
    return sub;
  }
  std::string OutputDirectory() const override { return out_dir_; }

  int Run(int, char**) override {
    StudyConfig cfg = LoadStudyConfig(config_paths_);
    seed_.Apply(cfg);
    const bool traces = traces_ != "none";
    const auto runs = RunStudy(cfg, ControllerNameList(), traces, threads_);
    PrintMetricsHeader();
    for (const auto& r : runs) PrintMetricsRow(r);
    WriteStudyFiles(out_dir_, runs, traces_ == "csv" ? TraceFormat::kCsv : TraceFormat::kNpy, threads_);
    fmt::print("wrote {}/metrics.csv and {} traces\n", out_dir_, traces ? runs.size() : 0);
    return 0;
  }

 private:
  std::string out_dir_ = "results/study", traces_ = "npy";
  std::vector<std::string> config_paths_;
  unsigned threads_ = 0;
  SeedOptions seed_;
};

}  // namespace

std::unique_ptr<Command> MakeStudyCommand() { return std::make_unique<StudyCommand>(); }

}  // namespace hydroarc::cli

// hydroarc reproduce: the whole study (identification, the studies, the noise floor, the
// held-out sweep) and the report with its claims.
#include "cli/command.hpp"
#include "cli/options.hpp"
#include "hydroarc/bench/reproduce/reproduce.hpp"

namespace hydroarc::cli {
namespace {

class ReproduceCommand : public Command {
 public:
  CLI::App* Declare(CLI::App& app) override {
    CLI::App* sub = app.add_subcommand("reproduce", "the whole study: identify, the six studies, the noise floor, a held-out sweep in each dead-band regime, report, claims");
    sub->add_option("--out", out_, "output directory (REPORT.md, figures/, study/, ...)");
    AddConfigOption(sub, config_paths_, "TOML config");
    sub->add_option("--threads", threads_, "worker threads (0: all cores)")->transform(ThreadsRange());
    sub->add_flag("--check", check_, "exit non-zero when a gating claim of the paper fails");
    sub->add_option("--sweep-plants", plants_, "plants of the report's sweep (0: none)")->transform(CountRange());
    AddPluginOption(sub, plugins);
    return sub;
  }
  std::string OutputDirectory() const override { return out_; }

  int Run(int, char**) override { return Reproduce(config_paths_, out_, check_, threads_, plants_); }

 private:
  std::string out_ = "results";
  std::vector<std::string> config_paths_;
  unsigned threads_ = 0;
  bool check_ = false;
  std::size_t plants_ = 64;
};

}  // namespace

std::unique_ptr<Command> MakeReproduceCommand() { return std::make_unique<ReproduceCommand>(); }

}  // namespace hydroarc::cli

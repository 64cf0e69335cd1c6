// hydroarc sweep and sweep-merge: the pipeline on N plants drawn from a ranges file (or a
// shard of them), and the join of a sweep's shards.
#include <fmt/format.h>

#include "cli/command.hpp"
#include "cli/options.hpp"
#include "hydroarc/bench/population/sweep.hpp"

namespace hydroarc::cli {
namespace {

class SweepCommand : public Command {
 public:
  CLI::App* Declare(CLI::App& app) override {
    CLI::App* sub =
        app.add_subcommand("sweep", "the pipeline on N plants drawn from a ranges file: plants.csv, runs.csv, summary");
    AddSweepOptions(sub, args_, true);  // its --plugin too: loaded by SweepSpecOf, before the config
    return sub;
  }
  // The sweep holds its output directory's lock itself (RunSweep), as hydroarc_mpi's ranks do.

  int Run(int, char**) override {
    const Shard shard = ParseShard(args_.shard);  // all input checked before anything is written
    const SweepSpec spec = SweepSpecOf(args_);
    const std::size_t n = RunSweep(spec, {args_.threads, shard, !args_.quiet}, args_.out);
    fmt::print("wrote {} plants x {} runs to {}/{}\n", n, kNumSets * spec.controllers.size(), args_.out,
               shard.count > 1 ? " (a part: join with sweep-merge)" : "");
    return 0;
  }

 private:
  SweepArgs args_;
};

class SweepMergeCommand : public Command {
 public:
  CLI::App* Declare(CLI::App& app) override {
    CLI::App* sub = app.add_subcommand("sweep-merge", "join the shards of one sweep into the files an unsharded run writes");
    sub->add_option("parts", parts_, "the parts' directories")->required()->check(CLI::ExistingDirectory);
    sub->add_option("--out", out_, "output directory")->required();
    AddPluginOption(sub, plugins);
    return sub;
  }

  int Run(int, char**) override {
    MergeSweeps({parts_.begin(), parts_.end()}, out_);  // under --out's lock
    fmt::print("merged {} parts into {}/\n", parts_.size(), out_);
    return 0;
  }

 private:
  std::vector<std::string> parts_;
  std::string out_;
};

}  // namespace

std::unique_ptr<Command> MakeSweepCommand() { return std::make_unique<SweepCommand>(); }
std::unique_ptr<Command> MakeSweepMergeCommand() { return std::make_unique<SweepMergeCommand>(); }

}  // namespace hydroarc::cli

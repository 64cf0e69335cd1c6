// hydroarc_mpi: `hydroarc sweep` and `hydroarc tune --population` over the ranks of an MPI job.
// sweep: rank r runs shard r of R into DIR/.parts/r, the ranks agree that every part is whole,
// and rank 0 merges them into DIR: the same bytes as one process writes (sweep-merge's
// guarantee). DIR must be on a filesystem every rank sees (a node's disk, a cluster's scratch).
// tune: rank r identifies and keeps a contiguous block of the training plants; rank 0 runs the
// optimiser and, for each candidate, broadcasts its gains, runs its own block and the nominal
// plant, and gathers the others' costs in plant order. A plant's cost does not depend on the
// rank that ran it, so the gains are those of one process, bit for bit.
#include <climits>
#include <filesystem>
#include <optional>
#include <system_error>
#include <stdexcept>
#include <string>
#include <vector>

#include <mpi.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "hydroarc/bench/core/files.hpp"
#include "hydroarc/bench/core/identify.hpp"
#include "hydroarc/bench/core/study_config.hpp"
#include "hydroarc/bench/core/tuning.hpp"
#include "hydroarc/bench/population/population_tuning.hpp"
#include "hydroarc/bench/population/sweep.hpp"
#include "cli/options.hpp"

namespace {

using namespace hydroarc;
namespace fs = std::filesystem;

// An error whose message a rank has already printed.
struct ReportedError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The lowest rank whose `ok` is false, on every rank; -1 when all are ok. That rank reports:
// one message, even where the error is a rank's own (a path only it cannot see).
int FirstFailure(bool ok, int rank) {
  int mine = ok ? INT_MAX : rank, first = INT_MAX;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return first == INT_MAX ? -1 : first;
}

// `tune --population` over the ranks (see the top of the file).
int Tune(const std::string& config_path, PopulationTuningSpec spec, const std::string& out, unsigned threads,
         bool quiet, const std::string& command, int rank, int ranks) {
  std::string error;
  StudyConfig base;
  TrainingPlants mine;
  const std::size_t first = spec.population * static_cast<std::size_t>(rank) / static_cast<std::size_t>(ranks);
  const std::size_t end = spec.population * static_cast<std::size_t>(rank + 1) / static_cast<std::size_t>(ranks);
  try {  // every rank checks the same input and seeds the nominal plant the same way
    base = LoadStudyConfig(config_path);
    CheckPopulationTuning(base, spec);
    SeedControllers(base.controllers, {SeedFromIdentification(base).theta0});
    mine = DrawTrainingPlants(base, spec, first, end, threads);
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (const int failed = FirstFailure(error.empty(), rank); failed >= 0) {
    if (rank == failed) fmt::print(stderr, "hydroarc_mpi: error: {}\n", error);
    return 2;
  }
  // Which plants each rank holds (invalid draws are left out), gathered on rank 0 in plant order.
  const int n_mine = static_cast<int>(mine.index.size());
  std::vector<int> counts(static_cast<std::size_t>(ranks)), offsets(static_cast<std::size_t>(ranks));
  MPI_Gather(&n_mine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  int total = 0;
  for (int r = 0; r < ranks; ++r) offsets[static_cast<std::size_t>(r)] = total, total += counts[static_cast<std::size_t>(r)];
  std::vector<unsigned long long> my_index(mine.index.begin(), mine.index.end()), all_index(static_cast<std::size_t>(total));
  MPI_Gatherv(my_index.data(), n_mine, MPI_UNSIGNED_LONG_LONG, all_index.data(), counts.data(), offsets.data(),
              MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);

  const ControllerEntry& entry = TunableController(spec.controller);
  std::vector<std::string> keys;
  for (const TuningAxis& a : entry.tuning) keys.push_back(a.key);
  std::vector<const StudyConfig*> own;
  for (const StudyConfig& c : mine.configs) own.push_back(&c);
  const int axes = static_cast<int>(keys.size());
  // One candidate on this rank's block: cost and failure as pairs of doubles, gathered on rank 0.
  // A rank whose evaluation throws still takes part in the gather (every rank meets the same
  // collectives, so none hangs) and reports its message; returns the lowest failed rank, or -1.
  auto run_block = [&](const std::vector<double>& gains, std::vector<double>* gathered) {
    std::vector<double> block;
    std::string failure;
    try {
      for (const PlantCost& p : EvaluateOn(own, spec.controller, entry.table, keys, gains, threads))
        block.push_back(p.cost), block.push_back(p.failed ? 1.0 : 0.0);
    } catch (const std::exception& e) {
      failure = e.what();
      block.assign(2 * static_cast<std::size_t>(n_mine), 0.0);
    }
    std::vector<int> c2(counts.size()), o2(counts.size());
    for (std::size_t r = 0; r < counts.size(); ++r) c2[r] = 2 * counts[r], o2[r] = 2 * offsets[r];
    if (gathered) gathered->assign(2 * static_cast<std::size_t>(total), 0.0);
    MPI_Gatherv(block.data(), 2 * n_mine, MPI_DOUBLE, gathered ? gathered->data() : nullptr, c2.data(), o2.data(),
                MPI_DOUBLE, 0, MPI_COMM_WORLD);
    const int failed = FirstFailure(failure.empty(), rank);
    if (failed == rank) fmt::print(stderr, "hydroarc_mpi: error: rank {}: {}\n", rank, failure);
    return failed;
  };
  if (rank != 0) {  // a worker: candidates until rank 0 says stop (also after a failed one)
    for (;;) {
      int go = 0;
      MPI_Bcast(&go, 1, MPI_INT, 0, MPI_COMM_WORLD);
      if (!go) break;
      std::vector<double> gains(static_cast<std::size_t>(axes));
      MPI_Bcast(gains.data(), axes, MPI_DOUBLE, 0, MPI_COMM_WORLD);
      (void)run_block(gains, nullptr);
    }
    int status = 0;
    MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return status;
  }
  std::vector<std::size_t> plants(all_index.begin(), all_index.end());
  auto evaluate = [&](const std::vector<double>& g) {
    int go = 1;
    MPI_Bcast(&go, 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<double> gains = g;
    MPI_Bcast(gains.data(), axes, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    std::vector<double> gathered;
    if (const int failed = run_block(gains, &gathered); failed >= 0)
      throw ReportedError(fmt::format("rank {} could not evaluate a candidate (its message above)", failed));
    std::vector<PlantCost> costs;
    for (int k = 0; k < total; ++k)
      costs.push_back({gathered[2 * static_cast<std::size_t>(k)], gathered[2 * static_cast<std::size_t>(k) + 1] != 0.0});
    StudyConfig nominal = base;
    SetTuningGains(nominal, entry.table, keys, gains);
    costs.push_back(CostOn(nominal, spec.controller));
    return costs;
  };
  int status = 0;
  try {
    const PopulationTuningResult t = TuneOverPopulation(base, spec, plants, evaluate, !quiet);
    fmt::print("best {} of {} evaluations over {} training plants on {} ranks: robust cost {:.5g} rad\n",
               t.spec.controller, t.log.size(), t.plants.size(), ranks, t.best.robust_cost);
    if (!out.empty()) WritePopulationTuning(t, out, command);
  } catch (const ReportedError&) {
    status = 2;  // the failing rank has said why
  } catch (const std::exception& e) {
    fmt::print(stderr, "hydroarc_mpi: error: {}\n", e.what());
    status = 2;
  }
  int stop = 0;
  MPI_Bcast(&stop, 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return status;
}

int Run(int argc, char** argv, int rank, int ranks) {
  CLI::App app{"hydroarc_mpi: hydroarc sweep and tune --population over the ranks of an MPI job (mpirun -n R hydroarc_mpi ...)"};
  app.require_subcommand(1);
  auto* sweep = app.add_subcommand("sweep", "the sweep of `hydroarc sweep`, shard r of R on rank r, merged by rank 0");
  SweepArgs args;
  args.threads = 1;  // one core per rank unless told otherwise
  AddSweepOptions(sweep, args, false);
  auto* tune = app.add_subcommand("tune", "`hydroarc tune --population`, the training plants spread over the ranks");
  PopulationTuningSpec tuning;
  std::string tune_config, tune_out;
  unsigned tune_threads = 1;
  bool tune_quiet = false;
  tune->add_option("--controller", tuning.controller, "a controller that declares tuning axes")->required();
  tune->add_option("--population", tuning.population, "N training plants")->required()->transform(PopulationRange());
  tune->add_option("--seed", tuning.seed, "the training plants' seed")->transform(SeedRange());
  tune->add_option("--method", tuning.method, "cmaes, sbplx or grid")->check(CLI::IsMember({"cmaes", "sbplx", "grid"}));
  tune->add_option("--budget", tuning.budget, "objective evaluations for cmaes")->transform(CountRange());
  tune->add_option("--ranges", tuning.ranges_path, "the ranges file")->check(CLI::ExistingFile);
  tune->add_option("--config", tune_config, "TOML config")->check(CLI::ExistingFile);
  tune->add_option("--out", tune_out, "write gains.toml, search.csv, plants.csv, convergence.png here");
  tune->add_option("--threads", tune_threads, "worker threads per rank")->transform(ThreadsRange());
  tune->add_flag("--quiet", tune_quiet, "no progress lines");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = rank == 0 ? app.exit(e) : e.get_exit_code();  // rank 0 prints CLI11's message
    return code == 0 ? 0 : 2;  // --help is no error; a refusal exits 2, as hydroarc's do
  }
  if (tune->parsed()) {
    std::string command = "hydroarc";  // as `hydroarc tune` records it: the files do not depend on the ranks
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    return Tune(tune_config, tuning, tune_out, tune_threads, tune_quiet || rank != 0, command, rank, ranks);
  }

  std::string error;
  SweepSpec spec;
  try {
    spec = SweepSpecOf(args);  // every rank checks the same input: all fail, or none
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (const int failed = FirstFailure(error.empty(), rank); failed >= 0) {
    if (rank == failed) fmt::print(stderr, "hydroarc_mpi: error: {}\n", error);
    return 2;
  }
  const fs::path out = args.out, parts = out / ".parts";
  if (ranks == 1) {  // one process: the plain sweep
    try {
      RunSweep(spec, {args.threads, {}, !args.quiet}, out);
    } catch (const std::exception& e) {
      fmt::print(stderr, "hydroarc_mpi: error: {}\n", e.what());
      return 2;
    }
    fmt::print("wrote {} plants to {}/\n", spec.plants, out.string());
    return 0;
  }
  // Rank 0 holds the parts' directory while the ranks write it: a second job into the same
  // --out is refused before it runs, and never removes the first one's parts.
  std::optional<OutputLock> parts_lock;
  if (rank == 0) {
    try {
      parts_lock.emplace(parts);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  if (const int failed = FirstFailure(error.empty(), rank); failed >= 0) {
    if (rank == failed) fmt::print(stderr, "hydroarc_mpi: error: {}\n", error);
    return 2;
  }
  try {
    RunSweep(spec, {args.threads, {static_cast<std::size_t>(rank), static_cast<std::size_t>(ranks)}, !args.quiet && rank == 0},
             parts / fmt::format("{}", rank));
  } catch (const std::exception& e) {
    error = fmt::format("rank {}: {}", rank, e.what());
  }
  // The ranks' parts go before the lock on them does (its release removes the lock file and
  // the directory it made): no other job's parts can be in there.
  auto drop_parts = [&] {
    std::error_code ignored;
    for (int r = 0; r < ranks; ++r) fs::remove_all(parts / fmt::format("{}", r), ignored);
    parts_lock.reset();
    fs::remove(parts, ignored);  // if still empty (a killed job's, which the lock did not make)
  };
  if (FirstFailure(error.empty(), rank) >= 0) {
    if (!error.empty()) fmt::print(stderr, "hydroarc_mpi: error: {}\n", error);  // every failing rank's own
    if (rank == 0) drop_parts();
    return 2;
  }
  int status = 0;
  if (rank == 0) {
    try {
      std::vector<fs::path> dirs;
      for (int r = 0; r < ranks; ++r) dirs.push_back(parts / fmt::format("{}", r));
      MergeSweeps(dirs, out);
      drop_parts();
      fmt::print("wrote {} plants from {} ranks to {}/\n", spec.plants, ranks, out.string());
    } catch (const std::exception& e) {
      fmt::print(stderr, "hydroarc_mpi: error: {}\n", e.what());
      drop_parts();  // a refused merge leaves no parts behind either
      status = 2;
    }
  }
  MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const int status = Run(argc, argv, rank, ranks);
  MPI_Finalize();
  return status;
}

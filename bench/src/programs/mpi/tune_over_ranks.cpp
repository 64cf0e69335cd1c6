// hydroarc_mpi tune: rank r identifies and keeps a contiguous block of the training plants;
// rank 0 runs the optimiser and, for each candidate, broadcasts its gains, runs its own block
// and the nominal plant, and gathers the others' costs in plant order. A plant's cost does not
// depend on the rank that ran it, so the gains are those of one process, bit for bit.
#include <cstddef>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "hydroarc/bench/core/identify.hpp"
#include "hydroarc/bench/core/study_config.hpp"
#include "hydroarc/bench/core/tuning.hpp"
#include "hydroarc/bench/population/population_tuning.hpp"
#include "mpi/commands.hpp"
#include "mpi/ranks.hpp"

namespace hydroarc::mpi {
namespace {

// The same input checked and the nominal plant seeded the same way on every rank; this
// rank's block of the training plants drawn and identified. Empty error when all went well.
std::string LoadBlock(const TuneArgs& args, int rank, int ranks, StudyConfig& base, TrainingPlants& mine) {
  const std::size_t n = args.spec.population, r = static_cast<std::size_t>(rank), R = static_cast<std::size_t>(ranks);
  try {
    base = LoadStudyConfig(args.config);
    CheckPopulationTuning(base, args.spec);
    SeedControllers(base.controllers, {SeedFromIdentification(base).theta0});
    mine = DrawTrainingPlants(base, args.spec, n * r / R, n * (r + 1) / R, args.threads);
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

// Which plants each rank holds (invalid draws are left out), gathered on rank 0 in plant order.
struct Layout {
  std::vector<int> counts, offsets;  ///< per rank, in plants
  int total = 0;
  std::vector<std::size_t> plants;   ///< every rank's plant indices in order (rank 0 only)
};

Layout GatherLayout(const TrainingPlants& mine, int ranks) {
  Layout l;
  const int n_mine = static_cast<int>(mine.index.size());
  l.counts.resize(static_cast<std::size_t>(ranks));
  l.offsets.resize(static_cast<std::size_t>(ranks));
  MPI_Gather(&n_mine, 1, MPI_INT, l.counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  for (std::size_t r = 0; r < l.counts.size(); ++r) l.offsets[r] = l.total, l.total += l.counts[r];
  std::vector<unsigned long long> my_index(mine.index.begin(), mine.index.end());
  std::vector<unsigned long long> all_index(static_cast<std::size_t>(l.total));
  MPI_Gatherv(my_index.data(), n_mine, MPI_UNSIGNED_LONG_LONG, all_index.data(), l.counts.data(), l.offsets.data(),
              MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  l.plants.assign(all_index.begin(), all_index.end());
  return l;
}

// One candidate on this rank's block: cost and failure as pairs of doubles, gathered on rank 0.
class BlockEvaluator {
 public:
  BlockEvaluator(const TuneArgs& args, const TrainingPlants& mine, const Layout& layout, int rank)
      : args_(args), entry_(TunableController(args.spec.controller)), layout_(layout), rank_(rank) {
    for (const TuningAxis& a : entry_.tuning) keys_.push_back(a.key);
    for (const StudyConfig& c : mine.configs) own_.push_back(&c);
  }

  const ControllerEntry& entry() const { return entry_; }
  const std::vector<std::string>& keys() const { return keys_; }
  int axes() const { return static_cast<int>(keys_.size()); }

  /// A rank whose evaluation throws still takes part in the gather (every rank meets the same
  /// collectives, so none hangs) and reports its message; returns the lowest failed rank, or -1.
  /// `gathered` (rank 0's): every plant's pair, in plant order.
  int Run(const std::vector<double>& gains, std::vector<double>* gathered) const {
    std::vector<double> block;
    std::string failure;
    try {
      for (const PlantCost& p : EvaluateOn(own_, args_.spec.controller, entry_.table, keys_, gains, args_.threads))
        block.push_back(p.cost), block.push_back(p.failed ? 1.0 : 0.0);
    } catch (const std::exception& e) {
      failure = e.what();
      block.assign(2 * own_.size(), 0.0);
    }
    std::vector<int> c2(layout_.counts.size()), o2(layout_.counts.size());
    for (std::size_t r = 0; r < c2.size(); ++r) c2[r] = 2 * layout_.counts[r], o2[r] = 2 * layout_.offsets[r];
    if (gathered) gathered->assign(2 * static_cast<std::size_t>(layout_.total), 0.0);
    MPI_Gatherv(block.data(), static_cast<int>(2 * own_.size()), MPI_DOUBLE, gathered ? gathered->data() : nullptr,
                c2.data(), o2.data(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
    const int failed = FirstFailure(failure.empty(), rank_);
    if (failed == rank_) fmt::print(stderr, "hydroarc_mpi: error: rank {}: {}\n", rank_, failure);
    return failed;
  }

 private:
  const TuneArgs& args_;
  const ControllerEntry& entry_;
  const Layout& layout_;
  int rank_;
  std::vector<std::string> keys_;
  std::vector<const StudyConfig*> own_;
};

// A worker rank: candidates until rank 0 says stop (also after a failed one), then its status.
int Worker(const BlockEvaluator& block) {
  for (;;) {
    int go = 0;
    MPI_Bcast(&go, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (!go) break;
    std::vector<double> gains(static_cast<std::size_t>(block.axes()));
    MPI_Bcast(gains.data(), block.axes(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
    (void)block.Run(gains, nullptr);
  }
  int status = 0;
  MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return status;
}

// Rank 0: the optimiser, each candidate's costs gathered from every rank plus the nominal
// plant's; then the stop and the status to the workers.
int Leader(const TuneArgs& args, const StudyConfig& base, const BlockEvaluator& block, const Layout& layout,
           int ranks) {
  auto evaluate = [&](const std::vector<double>& g) {
    int go = 1;
    MPI_Bcast(&go, 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<double> gains = g;
    MPI_Bcast(gains.data(), block.axes(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
    std::vector<double> gathered;
    if (const int failed = block.Run(gains, &gathered); failed >= 0)
      throw ReportedError(fmt::format("rank {} could not evaluate a candidate (its message above)", failed));
    std::vector<PlantCost> costs;
    for (std::size_t k = 0; k < static_cast<std::size_t>(layout.total); ++k)
      costs.push_back({gathered[2 * k], gathered[2 * k + 1] != 0.0});
    StudyConfig nominal = base;
    SetTuningGains(nominal, block.entry().table, block.keys(), gains);
    costs.push_back(CostOn(nominal, args.spec.controller));
    return costs;
  };
  int status = 0;
  try {
    const PopulationTuningResult t = TuneOverPopulation(base, args.spec, layout.plants, evaluate, !args.quiet);
    fmt::print("best {} of {} evaluations over {} training plants on {} ranks: robust cost {:.5g} rad\n",
               t.spec.controller, t.log.size(), t.plants.size(), ranks, t.best.robust_cost);
    if (!args.out.empty()) WritePopulationTuning(t, args.out, args.command);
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

}  // namespace

int TuneOverRanks(const TuneArgs& args, int rank, int ranks) {
  StudyConfig base;
  TrainingPlants mine;
  if (!AllRanksOk(LoadBlock(args, rank, ranks, base, mine), rank)) return 2;
  const Layout layout = GatherLayout(mine, ranks);
  const BlockEvaluator block(args, mine, layout, rank);
  return rank == 0 ? Leader(args, base, block, layout, ranks) : Worker(block);
}

}  // namespace hydroarc::mpi

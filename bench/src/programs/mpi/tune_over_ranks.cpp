// hydroarc_mpi tune: rank r identifies and keeps a contiguous block of the training plants;
// rank 0 runs the optimiser and its race and, for each block of plants the race asks for,
// broadcasts the candidate's gains and the plants' positions; each rank runs those it holds,
// rank 0 the nominal plant too, and rank 0 gathers the costs in the order asked. A plant's
// cost does not depend on the rank that ran it, and the race decides on each plant in its own
// order whatever the block, so the gains are those of one process, bit for bit.
#include <algorithm>
#include <cstddef>
#include <string>
#include <thread>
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
    ApplySeed(base, SeedFromIdentification(base));
    mine = DrawTrainingPlants(base, args.spec, n * r / R, n * (r + 1) / R, args.threads);
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

// Which plants each rank holds (invalid draws are left out): the counts on every rank, the
// indices gathered on rank 0 in plant order.
struct Layout {
  std::vector<int> counts, offsets;  ///< per rank, in plants (every rank's)
  int total = 0;
  std::vector<std::size_t> plants;   ///< every rank's plant indices in order (rank 0 only)
};

Layout GatherLayout(const TrainingPlants& mine, int ranks) {
  Layout l;
  const int n_mine = static_cast<int>(mine.index.size());
  l.counts.resize(static_cast<std::size_t>(ranks));
  l.offsets.resize(static_cast<std::size_t>(ranks));
  // Every rank needs the layout: each finds, for the positions asked, which are its own.
  MPI_Allgather(&n_mine, 1, MPI_INT, l.counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (std::size_t r = 0; r < l.counts.size(); ++r) l.offsets[r] = l.total, l.total += l.counts[r];
  std::vector<unsigned long long> my_index(mine.index.begin(), mine.index.end());
  std::vector<unsigned long long> all_index(static_cast<std::size_t>(l.total));
  MPI_Gatherv(my_index.data(), n_mine, MPI_UNSIGNED_LONG_LONG, all_index.data(), l.counts.data(), l.offsets.data(),
              MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  l.plants.assign(all_index.begin(), all_index.end());
  return l;
}

// One candidate on the positions asked: each rank runs those of its own plants, in the order
// asked; (cost, failed, runs) triples gathered on rank 0 and put back in that order.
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

  /// The rank holding training-plant position p (p < total).
  std::size_t OwnerOf(std::size_t p) const {
    std::size_t r = 0;
    while (r + 1 < layout_.offsets.size() && p >= static_cast<std::size_t>(layout_.offsets[r + 1])) ++r;
    return r;
  }

  /// A rank whose evaluation throws still takes part in the gather (every rank meets the same
  /// collectives, so none hangs) and reports its message; returns the lowest failed rank, or -1.
  /// `gathered` (rank 0's): each training position's triple, in the order of `positions`
  /// (positions ≥ total, the nominal plant, are left to the caller).
  int Run(const std::vector<double>& gains, const std::vector<std::size_t>& positions,
          std::vector<double>* gathered) const {
    const std::size_t R = layout_.counts.size();
    std::vector<int> counts(R, 0), offsets(R, 0);
    std::vector<std::size_t> local;  // this rank's plants among the positions, as its own indices
    for (std::size_t p : positions) {
      if (p >= static_cast<std::size_t>(layout_.total)) continue;
      const std::size_t owner = OwnerOf(p);
      counts[owner] += 3;
      if (owner == static_cast<std::size_t>(rank_)) local.push_back(p - static_cast<std::size_t>(layout_.offsets[owner]));
    }
    for (std::size_t r = 1; r < R; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
    std::vector<double> block;
    std::string failure;
    try {
      for (const PlantCost& p : EvaluateOn(own_, local, args_.spec.controller, entry_.table, keys_, gains, args_.threads))
        block.push_back(p.cost), block.push_back(p.failed ? 1.0 : 0.0), block.push_back(static_cast<double>(p.runs));
    } catch (const std::exception& e) {
      failure = e.what();
      block.assign(3 * local.size(), 0.0);
    }
    std::vector<double> by_rank;
    if (gathered) by_rank.assign(static_cast<std::size_t>(offsets[R - 1] + counts[R - 1]), 0.0);
    MPI_Gatherv(block.data(), static_cast<int>(block.size()), MPI_DOUBLE, gathered ? by_rank.data() : nullptr,
                counts.data(), offsets.data(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
    if (gathered) {  // rank by rank, each in the order asked → the order asked
      gathered->clear();
      std::vector<int> next = offsets;
      for (std::size_t p : positions) {
        if (p >= static_cast<std::size_t>(layout_.total)) continue;
        int& at = next[OwnerOf(p)];
        gathered->insert(gathered->end(), by_rank.begin() + at, by_rank.begin() + at + 3);
        at += 3;
      }
    }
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

// The gains and the positions of one block, from rank 0 to every rank.
void Broadcast(std::vector<double>& gains, std::vector<std::size_t>& positions) {
  MPI_Bcast(gains.data(), static_cast<int>(gains.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  int n = static_cast<int>(positions.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<unsigned long long> p(positions.begin(), positions.end());
  p.resize(static_cast<std::size_t>(n));
  MPI_Bcast(p.data(), n, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  positions.assign(p.begin(), p.end());
}

// A worker rank: candidates until rank 0 says stop (also after a failed one), then its status.
int Worker(const BlockEvaluator& block) {
  for (;;) {
    int go = 0;
    MPI_Bcast(&go, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (!go) break;
    std::vector<double> gains(static_cast<std::size_t>(block.axes()));
    std::vector<std::size_t> positions;
    Broadcast(gains, positions);
    (void)block.Run(gains, positions, nullptr);
  }
  int status = 0;
  MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return status;
}

// Rank 0: the optimiser, each candidate's costs gathered from every rank plus the nominal
// plant's; then the stop and the status to the workers.
int Leader(const TuneArgs& args, const StudyConfig& base, const BlockEvaluator& block, const Layout& layout,
           int ranks) {
  auto evaluate = [&](const std::vector<double>& g, const std::vector<std::size_t>& asked) {
    int go = 1;
    MPI_Bcast(&go, 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<double> gains = g;
    std::vector<std::size_t> positions = asked;
    Broadcast(gains, positions);
    std::vector<double> gathered;
    if (const int failed = block.Run(gains, positions, &gathered); failed >= 0)
      throw ReportedError(fmt::format("rank {} could not evaluate a candidate (its message above)", failed));
    std::vector<PlantCost> costs;
    std::size_t k = 0;
    for (std::size_t p : positions) {
      if (p < static_cast<std::size_t>(layout.total)) {
        costs.push_back({gathered[3 * k], gathered[3 * k + 1] != 0.0, static_cast<std::size_t>(gathered[3 * k + 2])});
        ++k;
      } else {  // the nominal plant, here
        StudyConfig nominal = base;
        SetTuningGains(nominal, block.entry().table, block.keys(), gains);
        costs.push_back(CostOn(nominal, args.spec.controller));
      }
    }
    return costs;
  };
  int status = 0;
  try {
    // Two plants a worker of every rank per block, as one process does with its threads.
    const unsigned threads = args.threads ? args.threads : std::max(1u, std::thread::hardware_concurrency());
    const std::size_t block_size = 2 * static_cast<std::size_t>(ranks) * threads;
    const PopulationTuningResult t =
        TuneOverPopulation(base, args.spec, layout.plants, evaluate, !args.quiet, block_size);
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

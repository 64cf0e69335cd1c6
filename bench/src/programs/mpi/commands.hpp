#pragma once
// hydroarc_mpi's two commands, one file each; main.cpp parses the options and calls one.
#include <string>
#include <vector>

#include "cli/options.hpp"
#include "hydroarc/bench/population/population_tuning.hpp"

namespace hydroarc::mpi {

/// `hydroarc_mpi sweep`: rank r runs shard r of R into DIR/.parts/r, the ranks agree that every
/// part is whole, and rank 0 merges them into DIR (sweep_over_ranks.cpp). Returns the exit code.
int SweepOverRanks(const SweepArgs& args, int rank, int ranks);

/// The options of `hydroarc_mpi tune`, as `hydroarc tune --population` takes them.
struct TuneArgs {
  PopulationTuningSpec spec;
  std::string out;
  std::vector<std::string> config;  ///< --config files, read in turn
  unsigned threads = 1;  ///< per rank
  bool quiet = false;
  std::string command;  ///< as `hydroarc tune` records it: the files do not depend on the ranks
};

/// `hydroarc_mpi tune`: rank r identifies and keeps a contiguous block of the training plants;
/// rank 0 runs the optimiser and gathers each candidate's costs in plant order
/// (tune_over_ranks.cpp). Returns the exit code.
int TuneOverRanks(const TuneArgs& args, int rank, int ranks);

}  // namespace hydroarc::mpi

// hydroarc_mpi: `hydroarc sweep` over the ranks of an MPI job (mpirun -n R hydroarc_mpi sweep
// ...). Rank r runs shard r of R into DIR/.parts/r, the ranks agree that every part is whole,
// and rank 0 merges them into DIR: the same bytes as one process writes (sweep-merge's
// guarantee). DIR must be on a filesystem every rank sees (a node's disk, a cluster's scratch).
#include <climits>
#include <filesystem>
#include <system_error>
#include <string>
#include <vector>

#include <mpi.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "hydroarc/bench/sweep.hpp"
#include "sweep_cli.hpp"

namespace {

using namespace hydroarc;
namespace fs = std::filesystem;

// The lowest rank whose `ok` is false, on every rank; -1 when all are ok. That rank reports:
// one message, even where the error is a rank's own (a path only it cannot see).
int FirstFailure(bool ok, int rank) {
  int mine = ok ? INT_MAX : rank, first = INT_MAX;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return first == INT_MAX ? -1 : first;
}

int Run(int argc, char** argv, int rank, int ranks) {
  CLI::App app{"hydroarc_mpi: hydroarc sweep over the ranks of an MPI job (mpirun -n R hydroarc_mpi sweep ...)"};
  app.require_subcommand(1);
  auto* sweep = app.add_subcommand("sweep", "the sweep of `hydroarc sweep`, shard r of R on rank r, merged by rank 0");
  SweepArgs args;
  args.threads = 1;  // one core per rank unless told otherwise
  AddSweepOptions(sweep, args, false);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return rank == 0 ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 2);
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
  try {
    RunSweep(spec, {args.threads, {static_cast<std::size_t>(rank), static_cast<std::size_t>(ranks)}, !args.quiet && rank == 0},
             parts / fmt::format("{}", rank));
  } catch (const std::exception& e) {
    error = fmt::format("rank {}: {}", rank, e.what());
  }
  if (FirstFailure(error.empty(), rank) >= 0) {
    if (!error.empty()) fmt::print(stderr, "hydroarc_mpi: error: {}\n", error);  // every failing rank's own
    std::error_code ignored;
    if (rank == 0) fs::remove_all(parts, ignored);
    return 2;
  }
  int status = 0;
  if (rank == 0) {
    try {
      std::vector<fs::path> dirs;
      for (int r = 0; r < ranks; ++r) dirs.push_back(parts / fmt::format("{}", r));
      MergeSweeps(dirs, out);
      fs::remove_all(parts);
      fmt::print("wrote {} plants from {} ranks to {}/\n", spec.plants, ranks, out.string());
    } catch (const std::exception& e) {
      fmt::print(stderr, "hydroarc_mpi: error: {}\n", e.what());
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

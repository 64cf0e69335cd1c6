#pragma once
// What hydroarc_mpi's two commands share: agreeing across the ranks that every one of them
// got on, so that all stop together and one of them says why.
#include <climits>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <mpi.h>

#include <fmt/format.h>

namespace hydroarc::mpi {

/// An error whose message a rank has already printed.
struct ReportedError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The lowest rank whose `ok` is false, on every rank; -1 when all are ok. That rank reports:
/// one message, even where the error is a rank's own (a path only it cannot see).
inline int FirstFailure(bool ok, int rank) {
  int mine = ok ? INT_MAX : rank, first = INT_MAX;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return first == INT_MAX ? -1 : first;
}

/// Whether every rank's `error` is empty; if not, the lowest failing rank prints its own.
inline bool AllRanksOk(const std::string& error, int rank) {
  const int failed = FirstFailure(error.empty(), rank);
  if (failed >= 0 && rank == failed) fmt::print(stderr, "hydroarc_mpi: error: {}\n", error);
  return failed < 0;
}

}  // namespace hydroarc::mpi

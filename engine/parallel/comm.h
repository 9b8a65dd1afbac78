#pragma once
// The MPI calls a decomposed run makes, behind one small class (Open MPI's C API; no transport of
// our own). Every operation is non-blocking underneath and waited for in one loop that also
// watches for a failure report: a rank that fails sends its reason to rank 0 (report_failure),
// and rank 0, wherever it waits, throws RankFailure with that reason instead of hanging on a
// rank that will never answer. Rank 0 then writes the failed result and aborts the job.
#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/common/error.h"

namespace brisance::parallel {

/// A run failed on some rank; what() names the rank and its reason.
class RankFailure : public RunError {
 public:
  RankFailure(int rank, const std::string& reason)
      : RunError("rank " + std::to_string(rank) + ": " + reason), rank_(rank) {}
  int rank() const { return rank_; }

 private:
  int rank_;
};

/// Counts what the exchanges move, for the benchmarks and the scaling model.
struct CommStats {
  std::uint64_t messages = 0;  ///< point-to-point messages sent
  std::uint64_t bytes = 0;     ///< their payload
  std::uint64_t collectives = 0;
  double wait_s = 0;  ///< wall time spent waiting for messages and collectives
};

class Comm {
 public:
  /// Duplicates MPI_COMM_WORLD (so nothing else on it can match our messages).
  Comm();
  ~Comm();
  Comm(const Comm&) = delete;
  Comm& operator=(const Comm&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  /// Element-wise sums (int64: exact; double: in rank order is not guaranteed, use for counts).
  void sum_in_place(std::span<std::int64_t> values);
  double max(double local);
  bool all(bool local);
  bool any(bool local) { return !all(!local); }
  /// Every rank's `local` bytes, concatenated in rank order, on every rank (equal sizes).
  std::vector<std::byte> all_gather(std::span<const std::byte> local);
  /// out[s] = what rank s passed as send[r] on this rank r (one int per rank pair).
  std::vector<int> all_to_all(const std::vector<int>& send);
  /// On rank 0: every rank's bytes in rank order and their sizes; elsewhere empty.
  std::vector<std::byte> gather_to_root(std::span<const std::byte> local,
                                        std::vector<std::size_t>* sizes = nullptr);

  /// Point-to-point round with the ranks in `peers` (the same set on both sides of every pair):
  /// sends send[k] to peers[k] and returns what peers[k] sent, sizes unknown in advance.
  std::vector<std::vector<std::byte>> exchange(const std::vector<int>& peers,
                                               const std::vector<std::vector<std::byte>>& send);
  /// The same with the receive sizes known (recv[k] already sized); no size round.
  void exchange_sized(const std::vector<int>& peers,
                      const std::vector<std::span<const std::byte>>& send,
                      const std::vector<std::span<std::byte>>& recv);

  /// This rank failed: tells rank 0 why (rank 0 throws RankFailure at its next wait).
  void report_failure(const std::string& reason);
  /// Ends every rank of the job (after rank 0 wrote what it could).
  [[noreturn]] void abort(int exit_code);

  CommStats& stats() { return stats_; }

 private:
  void wait_all(std::vector<MPI_Request>& requests);
  void post_failure_receive();
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
  int tag_ = 0;  // per exchange round, so rounds never cross
  MPI_Request failure_request_ = MPI_REQUEST_NULL;
  std::vector<char> failure_buffer_;
  CommStats stats_;
};

/// Initializes MPI for the process's lifetime (threads: only the main thread calls MPI) when it
/// was started by mpirun; finalizes at exit.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  /// True when the environment says mpirun (Open MPI or another PMI launcher) started us.
  static bool launched_by_mpirun();
  static bool active();
};

}  // namespace brisance::parallel

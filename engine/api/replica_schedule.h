#pragma once
// How a job's remaining replicas share its threads: several at once, each with a share of the
// threads, or one after another with all of them. A replica's bits do not depend on either.

namespace brisance {

/// `count` replicas from `first`, `at_once` of them running together with `threads_each`
/// OpenMP threads (and oneTBB workers) each. at_once == 1: one replica with all the threads.
struct ReplicaPhase {
  int first = 0;
  int count = 0;
  int at_once = 1;
  int threads_each = 1;
};

/// The next phase of replicas [next, end) on `threads` threads. Concurrent: as many at once as
/// there are threads (up to the replicas left), over the largest multiple of that number, so
/// that no thread idles while the last replica of a round runs; the remainder follows as the
/// next phase, with more threads each. Not concurrent (or one thread, or one replica left): one.
inline ReplicaPhase next_replica_phase(int next, int end, int threads, bool concurrent) {
  const int left = end - next;
  const int at_once = concurrent ? (threads < left ? threads : left) : 1;
  if (at_once <= 1) return {next, left > 0 ? 1 : 0, 1, threads};
  return {next, left - left % at_once, at_once, threads / at_once};
}

}  // namespace brisance

#pragma once
// Work split into fixed-size blocks, handed out to OpenMP threads one block at a time. The block partition depends only on
// the problem size, never on the thread count, and partial sums are combined in block order,
// so every reduction gives bit-identical results for any number of threads.
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace brisance {

inline constexpr std::size_t kBlock = 4096;

/// Calls f(begin, end) for consecutive blocks of [0, n), in parallel. A dynamic loop over blocks
/// measured faster here than a taskloop over the same blocks (full step, 9.3e4 particles, 2
/// threads: 12–20 ms against 22–26 ms; the task version also lost locality).
template <class F>
void for_blocks(std::size_t n, F&& f, std::size_t block = kBlock) {
  const std::size_t nb = (n + block - 1) / block;
  if (nb <= 1) {
    if (n) f(std::size_t{0}, n);
    return;
  }
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t b = 0; b < nb; ++b) f(b * block, std::min(n, (b + 1) * block));
}

/// Combines f(begin, end) over the blocks of [0, n) with `+=`, in block order. T is any value
/// type with `+=` (a double, or a struct of counters and sums).
template <class T, class F>
T blocked_reduce(std::size_t n, F&& f, std::size_t block = kBlock) {
  const std::size_t nb = (n + block - 1) / block;
  std::vector<T> partial(nb, T{});
  for_blocks(
      n, [&](std::size_t b0, std::size_t b1) { partial[b0 / block] = f(b0, b1); }, block);
  T s{};
  for (const T& p : partial) s += p;
  return s;
}

/// Sum of f(begin, end) over the blocks of [0, n), added in block order.
template <class F>
double blocked_sum(std::size_t n, F&& f, std::size_t block = kBlock) {
  return blocked_reduce<double>(n, std::forward<F>(f), block);
}

}  // namespace brisance

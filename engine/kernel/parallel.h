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

/// Calls f(b0, b1) for consecutive blocks of [begin, end), in parallel; `begin` is a multiple of
/// `block` (the blocks are those of [0, end)). A dynamic loop over blocks measured faster here
/// than a taskloop over the same blocks (full step, 9.3e4 particles, 2 threads: 12–20 ms against
/// 22–26 ms; the task version also lost locality).
template <class F>
void for_blocks_in(std::size_t begin, std::size_t end, F&& f, std::size_t block = kBlock) {
  if (end <= begin) return;
  const std::size_t nb = (end - begin + block - 1) / block;
  if (nb <= 1) {
    f(begin, end);
    return;
  }
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t b = 0; b < nb; ++b) f(begin + b * block, std::min(end, begin + (b + 1) * block));
}

/// Calls f(begin, end) for consecutive blocks of [0, n), in parallel.
template <class F>
void for_blocks(std::size_t n, F&& f, std::size_t block = kBlock) {
  for_blocks_in(0, n, std::forward<F>(f), block);
}

/// Combines the Parts f(b0, b1) of the blocks of [begin, end) into a T with `T += Part`, in
/// block order. T is any value type with `+=` (a double, a struct of counters and sums, or an
/// ExactSum of double Parts, which makes the total independent of how blocks are grouped).
template <class T, class Part = T, class F>
T blocked_reduce_in(std::size_t begin, std::size_t end, F&& f, std::size_t block = kBlock) {
  const std::size_t nb = end > begin ? (end - begin + block - 1) / block : 0;
  std::vector<Part> partial(nb, Part{});
  for_blocks_in(
      begin, end, [&](std::size_t b0, std::size_t b1) { partial[(b0 - begin) / block] = f(b0, b1); },
      block);
  T s{};
  for (const Part& p : partial) s += p;
  return s;
}

/// Combines f(begin, end) over the blocks of [0, n) with `+=`, in block order.
template <class T, class Part = T, class F>
T blocked_reduce(std::size_t n, F&& f, std::size_t block = kBlock) {
  return blocked_reduce_in<T, Part>(0, n, std::forward<F>(f), block);
}

/// Sum of f(begin, end) over the blocks of [0, n), added in block order.
template <class F>
double blocked_sum(std::size_t n, F&& f, std::size_t block = kBlock) {
  return blocked_reduce<double>(n, std::forward<F>(f), block);
}

}  // namespace brisance

#include "engine/model/beam_store.h"

#include <algorithm>
#include <cassert>
#include <numeric>

namespace brisance {

namespace {

template <class T>
void gather(std::vector<T>& a, const std::vector<std::size_t>& order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = a[order[k]];
  a.swap(out);
}

}  // namespace

std::size_t BeamStore::count_intact() const {
  return static_cast<std::size_t>(std::count(intact.begin(), intact.end(), std::uint8_t{1}));
}

void BeamStore::reserve(std::size_t n) {
  i.reserve(n);
  j.reserve(n);
  rest_length.reserve(n);
  ax.reserve(n);
  ay.reserve(n);
  az.reserve(n);
  stiffness_factor.reserve(n);
  intact.reserve(n);
}

void BeamStore::add(std::uint32_t a, std::uint32_t b, double rest_length_m, Vec3 rest_direction,
                    float stiffness) {
  // Keep the i < j convention; the chord direction runs i → j, so it flips with the ends.
  if (a > b) {
    std::swap(a, b);
    rest_direction = -rest_direction;
  }
  i.push_back(a);
  j.push_back(b);
  rest_length.push_back(rest_length_m);
  ax.push_back(rest_direction.x);
  ay.push_back(rest_direction.y);
  az.push_back(rest_direction.z);
  stiffness_factor.push_back(stiffness);
  intact.push_back(1);
}

void BeamStore::renumber(const std::vector<std::uint32_t>& order) {
  std::vector<std::uint32_t> new_id(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) new_id[order[k]] = static_cast<std::uint32_t>(k);
  for (std::size_t b = 0; b < size(); ++b) {
    std::uint32_t a = new_id[i[b]], c = new_id[j[b]];
    if (a > c) {
      std::swap(a, c);
      ax[b] = -ax[b];
      ay[b] = -ay[b];
      az[b] = -az[b];
    }
    i[b] = a;
    j[b] = c;
  }
}

void BeamStore::sort_by_ends() {
  std::vector<std::size_t> order(size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  // (i, j) pairs are unique in a scene, but a stable sort keeps duplicates (if any) in order.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t p, std::size_t q) {
    return i[p] != i[q] ? i[p] < i[q] : j[p] < j[q];
  });
  reorder(order);
}

void BeamStore::reorder(const std::vector<std::size_t>& order) {
  assert(order.size() == size());
  gather(i, order);
  gather(j, order);
  gather(rest_length, order);
  gather(ax, order);
  gather(ay, order);
  gather(az, order);
  gather(stiffness_factor, order);
  gather(intact, order);
}

std::size_t BeamStore::compact() {
  std::size_t w = 0;
  const std::size_t n = size();
  for (std::size_t b = 0; b < n; ++b) {
    if (!intact[b]) continue;
    if (w != b) {
      i[w] = i[b];
      j[w] = j[b];
      rest_length[w] = rest_length[b];
      ax[w] = ax[b];
      ay[w] = ay[b];
      az[w] = az[b];
      stiffness_factor[w] = stiffness_factor[b];
      intact[w] = intact[b];
    }
    ++w;
  }
  i.resize(w);
  j.resize(w);
  rest_length.resize(w);
  ax.resize(w);
  ay.resize(w);
  az.resize(w);
  stiffness_factor.resize(w);
  intact.resize(w);
  return n - w;
}

}  // namespace brisance

#include "engine/parallel/load_states.h"

#include <algorithm>
#include <cstring>
#include <string_view>

#include "engine/common/error.h"
#include "engine/parallel/bytes.h"

namespace brisance::parallel {

namespace {

using Kind = StateField::Kind;
using Element = StateField::Element;

std::size_t value_bytes(const StateField& f, std::uint64_t count) {
  return f.kind == Kind::vector ? count * f.elem_size : f.elem_size;
}

/// A state stream cut into its fields' values (a vector's elements, without their count).
/// `counts` (per field) checks the vectors' lengths when given.
std::vector<std::string_view> split_fields(const std::string& s, const std::vector<StateField>& fields,
                                           const std::vector<std::uint64_t>* counts) {
  const auto bad = [] {
    throw InputError("checkpoint",
                     "a load's state in the checkpoint does not have the layout this job's load writes");
  };
  std::vector<std::string_view> out;
  std::size_t at = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const StateField& f = fields[i];
    std::uint64_t n = 1;
    if (f.kind == Kind::vector) {
      if (s.size() - at < sizeof n) bad();
      std::memcpy(&n, s.data() + at, sizeof n);
      at += sizeof n;
      if (counts && n != (*counts)[i]) bad();
      if (f.elem_size > 0 && n > (s.size() - at) / f.elem_size) bad();
    }
    const std::size_t b = value_bytes(f, n);
    if (s.size() - at < b) bad();
    out.emplace_back(s.data() + at, b);
    at += b;
  }
  if (at != s.size()) bad();
  return out;
}

void append_field(std::string& out, const StateField& f, std::string_view value) {
  if (f.kind == Kind::vector) {
    const std::uint64_t n = f.elem_size ? value.size() / f.elem_size : 0;
    out.append(reinterpret_cast<const char*>(&n), sizeof n);
  }
  out.append(value);
}

/// Element k's marker: the value k (doubles, integers; little-endian bytes for an integer of
/// any width) or k mod 251 + 1 (bytes: never 0, so an untouched zero is not a marker).
void put_marker(char* e, const StateField& f, std::uint64_t k) {
  switch (f.element) {
    case Element::doubles: {
      const double v = static_cast<double>(k);
      for (std::size_t d = 0; d < f.elem_size / sizeof v; ++d) std::memcpy(e + d * sizeof v, &v, sizeof v);
      break;
    }
    case Element::wide_integer:
      for (std::size_t b = 0; b < f.elem_size; ++b) e[b] = static_cast<char>(b < 8 ? (k >> (8 * b)) & 0xff : 0);
      break;
    case Element::byte:
      e[0] = static_cast<char>(k % 251 + 1);
      break;
    case Element::other:
      break;
  }
}

/// The marker element e holds, or UINT64_MAX when it holds none of 0..n-1.
std::uint64_t read_marker(const char* e, const StateField& f, std::uint64_t n) {
  std::uint64_t k = UINT64_MAX;
  if (f.element == Element::doubles) {
    double v;
    std::memcpy(&v, e, sizeof v);
    if (!(v >= 0 && v < static_cast<double>(n)) || v != static_cast<double>(static_cast<std::uint64_t>(v)))
      return UINT64_MAX;
    k = static_cast<std::uint64_t>(v);
    for (std::size_t d = 1; d < f.elem_size / sizeof v; ++d) {
      double w;
      std::memcpy(&w, e + d * sizeof w, sizeof w);
      if (w != v) return UINT64_MAX;
    }
  } else if (f.element == Element::wide_integer) {
    k = 0;
    for (std::size_t b = 0; b < f.elem_size; ++b) {
      const std::uint64_t byte = static_cast<unsigned char>(e[b]);
      if (b < 8) k |= byte << (8 * b);
      else if (byte != 0) return UINT64_MAX;
    }
  }
  return k < n ? k : UINT64_MAX;
}

bool markers_agree(std::string_view rank_value, const std::vector<std::uint64_t>& origin) {
  if (rank_value.size() != origin.size()) return false;
  for (std::size_t i = 0; i < origin.size(); ++i)
    if (static_cast<unsigned char>(rank_value[i]) != origin[i] % 251 + 1) return false;
  return true;
}

std::vector<std::byte> pack_origins(const std::vector<std::vector<std::uint64_t>>& origin) {
  std::vector<std::uint64_t> flat;
  for (const auto& o : origin) {
    flat.push_back(o.size());
    flat.insert(flat.end(), o.begin(), o.end());
  }
  return to_bytes(flat);
}

}  // namespace

LoadStateMap::LoadStateMap(Comm& comm, Load& load, const ParticleRenumbering& to_local, const Model& local)
    : root_(comm.rank() == 0) {
  std::string real;
  {
    StateWriter w(real, &fields_);
    load.save_state(w);
  }
  const std::vector<std::string_view> whole_values = split_fields(real, fields_, nullptr);
  for (std::size_t i = 0; i < fields_.size(); ++i)
    if (fields_[i].kind == Kind::vector && fields_[i].element == Element::other && !whole_values[i].empty())
      unmappable_ = "its state holds a vector of records no marker can follow";
  if (!unmappable_.empty()) {
    // Identical on every rank (the same load on the same scene): no rank marks, none gathers.
    load.renumber(to_local, local);
    return;
  }

  // Marked copy of the whole state → the load → renumbered to this rank → read back.
  std::string marked;
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    std::string v(whole_values[i]);
    const StateField& f = fields_[i];
    if (f.kind == Kind::vector)
      for (std::uint64_t k = 0; k < f.count; ++k) put_marker(v.data() + k * f.elem_size, f, k);
    append_field(marked, f, v);
  }
  {
    StateReader r(marked);
    load.restore_state(r);
    r.expect_end();
  }
  load.renumber(to_local, local);
  std::string rank_marked;
  std::vector<StateField> rank_fields;
  {
    StateWriter w(rank_marked, &rank_fields);
    load.save_state(w);
  }
  const auto differs = [&](const char* what) {
    throw RunError(std::string("splitting a load's state over ranks: ") + what);
  };
  if (rank_fields.size() != fields_.size()) differs("its rank part writes another number of fields");
  for (std::size_t i = 0; i < fields_.size(); ++i)
    if (rank_fields[i].kind != fields_[i].kind || rank_fields[i].elem_size != fields_[i].elem_size)
      differs("its rank part writes other fields");
  const std::vector<std::string_view> rank_values = split_fields(rank_marked, rank_fields, nullptr);

  origin_.assign(fields_.size(), {});
  std::vector<std::uint64_t> counts(fields_.size(), 0);
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    const StateField& f = fields_[i];
    if (f.kind != Kind::vector) continue;
    counts[i] = rank_fields[i].count;
    if (f.element == Element::byte) continue;  // below, once the others are known
    for (std::uint64_t k = 0; k < counts[i]; ++k) {
      const std::uint64_t g = read_marker(rank_values[i].data() + k * f.elem_size, f, f.count);
      if (g == UINT64_MAX) differs("the load's renumbering changed its values (a marker was lost)");
      origin_[i].push_back(g);
    }
  }
  // Byte vectors: the map of a marked vector of the same lengths (nearest first), the
  // identity, or this rank's slice in rank order.
  const std::vector<std::uint64_t> all_counts =
      from_bytes<std::uint64_t>(comm.all_gather(std::as_bytes(std::span(counts))));
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    const StateField& f = fields_[i];
    if (f.kind != Kind::vector || f.element != Element::byte) continue;
    std::vector<const std::vector<std::uint64_t>*> candidates;
    std::vector<std::size_t> by_distance;
    for (std::size_t j = 0; j < fields_.size(); ++j)
      if (j != i && fields_[j].kind == Kind::vector && fields_[j].element != Element::byte &&
          fields_[j].count == f.count && counts[j] == counts[i])
        by_distance.push_back(j);
    std::stable_sort(by_distance.begin(), by_distance.end(), [&](std::size_t a, std::size_t b) {
      const auto d = [&](std::size_t j) { return j < i ? i - j : j - i + fields_.size(); };
      return d(a) < d(b);
    });
    for (std::size_t j : by_distance) candidates.push_back(&origin_[j]);
    std::vector<std::uint64_t> identity(counts[i]), slice(counts[i]);
    std::uint64_t offset = 0;
    for (int r = 0; r < comm.rank(); ++r) offset += all_counts[r * fields_.size() + i];
    for (std::uint64_t k = 0; k < counts[i]; ++k) identity[k] = k, slice[k] = offset + k;
    if (counts[i] == f.count) candidates.push_back(&identity);
    if (offset + counts[i] <= f.count) candidates.push_back(&slice);
    for (const auto* c : candidates)
      if (markers_agree(rank_values[i], *c)) {
        origin_[i] = *c;
        break;
      }
    if (origin_[i].size() == counts[i]) continue;
    // No map: the run can still start when the vector holds one value throughout (a fresh
    // load's flags), but its checkpoints cannot be gathered.
    const std::string_view w = whole_values[i];
    if (!w.empty() && w.find_first_not_of(w[0]) != std::string_view::npos)
      differs("a byte vector of its state follows no map its markers agree with, and its entries differ");
    origin_[i].assign(counts[i], 0);
    unmappable_ = "a byte vector of its state follows no map (entries in another order than the particles')";
  }
  if (!comm.all(unmappable_.empty()) && unmappable_.empty())
    unmappable_ = "another rank's part of its state follows no map";
  {
    const std::string share = share_of(real);  // the reader points into it
    StateReader r(share);
    load.restore_state(r);
    r.expect_end();
  }
  std::vector<std::size_t> sizes;
  const std::vector<std::byte> origins = comm.gather_to_root(pack_origins(origin_), &sizes);
  if (comm.rank() != 0) return;
  const std::vector<std::uint64_t> flat = from_bytes<std::uint64_t>(origins);
  std::size_t at = 0;
  rank_origin_.resize(comm.size());
  for (int r = 0; r < comm.size(); ++r) {
    rank_origin_[r].resize(fields_.size());
    for (auto& o : rank_origin_[r]) {
      const std::uint64_t n = flat[at++];
      o.assign(flat.begin() + at, flat.begin() + at + n);
      at += n;
    }
  }
}

std::string LoadStateMap::rank_share(const std::string& whole) const {
  if (!unmappable_.empty()) throw RunError("a load's state cannot be split over ranks: " + unmappable_);
  return share_of(whole);
}

std::string LoadStateMap::share_of(const std::string& whole) const {
  std::vector<std::uint64_t> counts;
  for (const StateField& f : fields_) counts.push_back(f.count);
  const std::vector<std::string_view> values = split_fields(whole, fields_, &counts);
  std::string out;
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    const StateField& f = fields_[i];
    if (f.kind == Kind::vector) {
      std::string v;
      for (std::uint64_t g : origin_[i]) v.append(values[i].substr(g * f.elem_size, f.elem_size));
      append_field(out, f, v);
    } else if (f.kind == Kind::exact_sum && !root_) {
      const ExactSum::Words zero = ExactSum().words();
      append_field(out, f, std::string_view(reinterpret_cast<const char*>(zero.data()), sizeof zero));
    } else {
      append_field(out, f, values[i]);
    }
  }
  return out;
}

std::string LoadStateMap::whole(Comm& comm, const std::string& share) const {
  if (!unmappable_.empty()) throw RunError("a load's state cannot be gathered from the ranks: " + unmappable_);
  std::vector<std::size_t> sizes;
  const std::vector<std::byte> all = comm.gather_to_root(std::as_bytes(std::span(share)), &sizes);
  if (!root_) return {};
  // Every value starts unset; each rank fills its elements, and a value two ranks hold must agree.
  std::vector<std::string> values(fields_.size());
  std::vector<std::vector<unsigned char>> set(fields_.size());
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    const StateField& f = fields_[i];
    values[i].assign(value_bytes(f, f.kind == Kind::vector ? f.count : 1), '\0');
    set[i].assign(f.kind == Kind::vector ? f.count : 1, 0);
  }
  std::vector<ExactSum::Words> sums(fields_.size(), ExactSum().words());
  std::size_t at = 0;
  for (int r = 0; r < comm.size(); ++r) {
    const std::string mine(reinterpret_cast<const char*>(all.data()) + at, sizes[r]);
    at += sizes[r];
    std::vector<std::uint64_t> counts;
    for (const auto& o : rank_origin_[r]) counts.push_back(o.size());
    for (std::size_t i = 0; i < fields_.size(); ++i)
      if (fields_[i].kind != Kind::vector) counts[i] = 1;
    const std::vector<std::string_view> v = split_fields(mine, fields_, &counts);
    for (std::size_t i = 0; i < fields_.size(); ++i) {
      const StateField& f = fields_[i];
      const auto place = [&](std::uint64_t slot, std::string_view bytes) {
        char* to = values[i].data() + slot * bytes.size();
        if (set[i][slot] && std::memcmp(to, bytes.data(), bytes.size()) != 0)
          throw RunError("a load's state differs between ranks where every rank holds the same value "
                         "(field " + std::to_string(i) + "); the checkpoint cannot be written");
        std::memcpy(to, bytes.data(), bytes.size());
        set[i][slot] = 1;
      };
      if (f.kind == Kind::vector) {
        for (std::size_t k = 0; k < rank_origin_[r][i].size(); ++k)
          place(rank_origin_[r][i][k], v[i].substr(k * f.elem_size, f.elem_size));
      } else if (f.kind == Kind::exact_sum) {
        ExactSum::Words w;
        std::memcpy(w.data(), v[i].data(), sizeof w);
        for (std::size_t d = 0; d < w.size(); ++d) sums[i][d] += w[d];
      } else {
        place(0, v[i]);
      }
    }
  }
  std::string out;
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    const StateField& f = fields_[i];
    if (f.kind == Kind::exact_sum) {
      const ExactSum::Words w = ExactSum::from_words(sums[i]).words();
      append_field(out, f, std::string_view(reinterpret_cast<const char*>(w.data()), sizeof w));
      continue;
    }
    for (unsigned char s : set[i])
      if (!s)
        throw RunError("a load's state has an entry no rank holds (field " + std::to_string(i) +
                       "); the checkpoint cannot be written");
    append_field(out, f, values[i]);
  }
  return out;
}

}  // namespace brisance::parallel

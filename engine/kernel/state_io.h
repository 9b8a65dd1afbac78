#pragma once
// The byte stream a checkpoint stores the kernel's changing state in (engine/io/checkpoint.h):
// trivially copyable values and vectors of them, in the host's byte order (checkpoints are
// resumed on the machine type that wrote them; the file header records the order). Each part
// of the kernel writes its own fields and reads them back in the same order.
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "engine/common/error.h"
#include "engine/common/exact_sum.h"
#include "engine/common/vec3.h"

namespace brisance {

/// One value a StateWriter wrote, as its optional log records it: what a run split over ranks
/// needs to map a load's state between one rank's part and the whole scene's layout
/// (engine/parallel/load_states.h) without knowing the load.
struct StateField {
  enum class Kind : std::uint8_t { scalar, vector, exact_sum };
  /// What an element is made of: doubles (double, Vec3), an integer of 4 or more bytes, one
  /// byte, or anything else.
  enum class Element : std::uint8_t { doubles, wide_integer, byte, other };
  Kind kind = Kind::scalar;
  Element element = Element::other;
  std::size_t offset = 0;     ///< first byte of the value (of the elements, for a vector)
  std::size_t elem_size = 0;  ///< bytes of the value (of one element, for a vector)
  std::uint64_t count = 1;    ///< elements (1 for a scalar or an exact sum)
};

class StateWriter {
 public:
  explicit StateWriter(std::string& out, std::vector<StateField>* log = nullptr)
      : out_(out), log_(log) {}
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    note<T>(StateField::Kind::scalar, 1);
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void put(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    raw(static_cast<std::uint64_t>(v.size()));
    note<T>(StateField::Kind::vector, v.size());
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put(const std::vector<bool>&) = delete;
  void put(const std::string& s) {
    raw(static_cast<std::uint64_t>(s.size()));
    note<char>(StateField::Kind::vector, s.size());
    out_.append(s);
  }
  template <class T>
  void put(const std::vector<std::vector<T>>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    for (const auto& x : v) put(x);
  }
  /// An exact sum as its words (ExactSum::words), not its rounded value: a resumed run adds on
  /// to the same exact sum.
  void put(const ExactSum& s) {
    note<ExactSum::Words>(StateField::Kind::exact_sum, 1);
    raw(s.words());
  }
  void put(const std::vector<std::string>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    for (const auto& x : v) put(x);
  }

 private:
  template <class T>
  void raw(const T& v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void note(StateField::Kind kind, std::uint64_t count) {
    if (!log_) return;
    using E = StateField::Element;
    const E e = std::is_same_v<T, double> || std::is_same_v<T, Vec3> ? E::doubles
                : std::is_integral_v<T> && sizeof(T) >= 4            ? E::wide_integer
                : sizeof(T) == 1                                     ? E::byte
                                                                     : E::other;
    log_->push_back({kind, e, out_.size(), sizeof(T), count});
  }
  std::string& out_;
  std::vector<StateField>* log_;
};

/// Reads what a StateWriter wrote. A stream that ends early or holds an impossible length is
/// refused (InputError on "checkpoint"): the file was cut or written by another layout.
class StateReader {
 public:
  StateReader(const char* data, std::size_t size) : p_(data), end_(data + size) {}
  explicit StateReader(const std::string& s) : StateReader(s.data(), s.size()) {}

  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    need(sizeof(T));
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return v;
  }
  template <class T>
  void get(T& v) {
    v = get<T>();
  }
  template <class T>
  void get(std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto n = get<std::uint64_t>();
    if (n > remaining() / sizeof(T)) fail();
    v.resize(n);
    std::memcpy(v.data(), p_, n * sizeof(T));
    p_ += n * sizeof(T);
  }
  void get(std::string& s) {
    const auto n = get<std::uint64_t>();
    need(n);
    s.assign(p_, n);
    p_ += n;
  }
  template <class T>
  void get(std::vector<std::vector<T>>& v) {
    get_each(v);
  }
  void get(std::vector<std::string>& v) { get_each(v); }
  void get(ExactSum& s) { s = ExactSum::from_words(get<ExactSum::Words>()); }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  /// Refuses trailing bytes: a reader that stops early has a different layout.
  void expect_end() const {
    if (p_ != end_) fail();
  }

 private:
  /// A count, then that many items (each at least a u64 count itself).
  template <class V>
  void get_each(V& v) {
    const auto n = get<std::uint64_t>();
    if (n > remaining() / sizeof(std::uint64_t)) fail();
    v.resize(n);
    for (auto& x : v) get(x);
  }
  void need(std::size_t n) const {
    if (n > remaining()) fail();
  }
  [[noreturn]] static void fail() {
    throw InputError("checkpoint",
                     "the kernel state in the checkpoint does not match this build's layout "
                     "(truncated or written by another version)");
  }
  const char* p_;
  const char* end_;
};

}  // namespace brisance

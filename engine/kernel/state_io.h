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

namespace brisance {

class StateWriter {
 public:
  explicit StateWriter(std::string& out) : out_(out) {}
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void put(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(static_cast<std::uint64_t>(v.size()));
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put(const std::vector<bool>&) = delete;
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    out_.append(s);
  }
  template <class T>
  void put(const std::vector<std::vector<T>>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    for (const auto& x : v) put(x);
  }
  /// An exact sum as its words (ExactSum::words), not its rounded value: a resumed run adds on
  /// to the same exact sum.
  void put(const ExactSum& s) { put(s.words()); }
  void put(const std::vector<std::string>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    for (const auto& x : v) put(x);
  }

 private:
  std::string& out_;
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

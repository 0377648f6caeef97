// Running state of a plugin, written out and read back (plugin ABI v2 and later).
//
// A C++ plugin lists the members its Step changes in one visitor:
//
//   template <class S> void State(S& s) { s(integral_, last_error_, noise_); }
//
// and the wrapper (<fathom/plugin.hpp>) uses it to save, restore and reset
// the instance, so the host can reset a run, clone it or save it mid-run.
// Members that configure fixes (gains, schedules, tables, pointers into the
// bus) are not state and are not listed. A plugin without running state
// writes `template <class S> void State(S&) {}`.
//
// What a State visitor may list: arithmetic values and enums, any trivially
// copyable struct (copied whole, e.g. fathom::math::Gaussian, std::mt19937_64),
// Eigen matrices (fixed-size as their coefficients, dynamic with their
// dimensions), std::vector, std::deque, std::array and C arrays,
// std::optional, std::pair, std::map of those, std::string, and any type that
// has a State visitor of its own (the visitor wins over a whole copy, also
// inside arrays and vectors). Pointers are refused at compile time: an
// address is meaningless in another instance. A trivially copyable struct is
// copied with every member, so it must hold no pointer.
//
// The bytes are native-endian and meant for the same build on the same
// machine (a clone, a checkpoint to resume); they are not an archive format.
#ifndef FATHOM_STATE_H_
#define FATHOM_STATE_H_

#include <array>
#include <cstdint>
#include <cstring>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace fathom {

class StateWriter;
class StateReader;

namespace state_detail {
template <class T, class S, class = void>
struct HasStateVisitor : std::false_type {};
template <class T, class S>
struct HasStateVisitor<T, S, std::void_t<decltype(std::declval<T&>().State(std::declval<S&>()))>> : std::true_type {};
// Eigen matrices and arrays (anything with compile-time dimensions and data()).
template <class T, class = void>
struct IsEigen : std::false_type {};
template <class T>
struct IsEigen<T, std::void_t<decltype(T::RowsAtCompileTime), decltype(T::ColsAtCompileTime),
                              decltype(std::declval<T&>().data())>> : std::true_type {};
template <class T>
constexpr bool EigenFixed() {
  if constexpr (IsEigen<T>::value)
    return T::RowsAtCompileTime > 0 && T::ColsAtCompileTime > 0;
  else
    return false;
}
// Copied as raw bytes: trivially copyable, no pointer, no visitor, and for
// arrays, elements that are bulk themselves.
template <class T>
struct Bulk : std::bool_constant<std::is_trivially_copyable_v<T> && !std::is_pointer_v<T> &&
                                 !HasStateVisitor<T, StateWriter>::value && !IsEigen<T>::value> {};
template <class U, size_t N>
struct Bulk<std::array<U, N>> : Bulk<U> {};
template <class U, size_t N>
struct Bulk<U[N]> : Bulk<U> {};
template <class T>
inline constexpr bool kBulk = Bulk<T>::value;
}  // namespace state_detail

// Appends the listed values to a byte buffer.
class StateWriter {
 public:
  explicit StateWriter(std::vector<unsigned char>* out) : out_(out) {}
  template <class... T>
  void operator()(const T&... values) {
    (Write(values), ...);
  }

 private:
  void Bytes(const void* p, size_t n) {
    // resize + memcpy rather than insert(end, p, p + n): the same bytes, and
    // GCC 12 sees no -Wstringop-overflow false positive in it once inlined.
    if (n == 0) return;
    const size_t at = out_->size();
    out_->resize(at + n);
    std::memcpy(out_->data() + at, p, n);
  }
  void Count(size_t n) {
    const uint64_t c = n;
    Bytes(&c, sizeof c);
  }
  template <class T>
  void Write(const T& v) {
    static_assert(!std::is_pointer_v<T>, "a pointer is not running state: list what it points to");
    if constexpr (state_detail::HasStateVisitor<T, StateWriter>::value) {
      const_cast<T&>(v).State(*this);
    } else if constexpr (state_detail::kBulk<T>) {
      Bytes(&v, sizeof v);
    } else if constexpr (std::is_array_v<T>) {
      for (const auto& u : v) Write(u);
    } else if constexpr (state_detail::EigenFixed<T>()) {
      Bytes(v.data(), sizeof(*v.data()) * static_cast<size_t>(v.size()));
    } else if constexpr (state_detail::IsEigen<T>::value) {
      Count(static_cast<size_t>(v.rows()));
      Count(static_cast<size_t>(v.cols()));
      Bytes(v.data(), sizeof(*v.data()) * static_cast<size_t>(v.size()));
    } else {
      WriteOther(v);
    }
  }
  void WriteOther(const std::string& s) {
    Count(s.size());
    Bytes(s.data(), s.size());
  }
  template <class U, class A>
  void WriteOther(const std::vector<U, A>& v) {
    Count(v.size());
    if constexpr (state_detail::kBulk<U>) {
      Bytes(v.data(), sizeof(U) * v.size());
    } else {
      for (const U& u : v) Write(u);
    }
  }
  template <class U, class A>
  void WriteOther(const std::deque<U, A>& v) {
    Count(v.size());
    for (const U& u : v) Write(u);
  }
  template <class U, size_t N>
  void WriteOther(const std::array<U, N>& v) {
    for (const U& u : v) Write(u);
  }
  template <class U>
  void WriteOther(const std::optional<U>& v) {
    Write(v.has_value());
    if (v) Write(*v);
  }
  template <class A, class B>
  void WriteOther(const std::pair<A, B>& v) {
    Write(v.first);
    Write(v.second);
  }
  template <class K, class V, class C, class A>
  void WriteOther(const std::map<K, V, C, A>& m) {
    Count(m.size());
    for (const auto& kv : m) {
      Write(kv.first);
      Write(kv.second);
    }
  }
  template <class T>
  void WriteOther(const T&) {
    static_assert(sizeof(T) == 0, "this type cannot be saved as running state: give it a State(S&) visitor");
  }

  std::vector<unsigned char>* out_;
};

// Reads values back in the order a StateWriter wrote them. Reading past the
// end (or an implausible count) sets ok() to false and leaves values alone.
class StateReader {
 public:
  StateReader(const void* data, size_t size)
      : p_(static_cast<const unsigned char*>(data)), end_(p_ + size) {}
  template <class... T>
  void operator()(T&... values) {
    (Read(values), ...);
  }
  bool ok() const { return ok_; }
  // True when every byte was read and nothing went wrong.
  bool done() const { return ok_ && p_ == end_; }

 private:
  bool Bytes(void* out, size_t n) {
    if (!ok_ || static_cast<size_t>(end_ - p_) < n) return ok_ = false;
    if (n) std::memcpy(out, p_, n);
    p_ += n;
    return true;
  }
  bool Count(size_t* n, size_t min_element_bytes) {
    uint64_t c = 0;
    if (!Bytes(&c, sizeof c)) return false;
    if (min_element_bytes && c > static_cast<uint64_t>(end_ - p_) / min_element_bytes) return ok_ = false;
    *n = static_cast<size_t>(c);
    return true;
  }
  template <class T>
  void Read(T& v) {
    if constexpr (state_detail::HasStateVisitor<T, StateReader>::value) {
      v.State(*this);
    } else if constexpr (state_detail::kBulk<T>) {
      Bytes(&v, sizeof v);
    } else if constexpr (std::is_array_v<T>) {
      for (auto& u : v) Read(u);
    } else if constexpr (state_detail::EigenFixed<T>()) {
      Bytes(v.data(), sizeof(*v.data()) * static_cast<size_t>(v.size()));
    } else if constexpr (state_detail::IsEigen<T>::value) {
      size_t r = 0, c = 0;
      if (!Count(&r, 0) || !Count(&c, 0)) return;
      // Dimensions that do not fit the bytes left, or a fixed dimension that differs, are refused.
      if ((c != 0 && r > static_cast<size_t>(end_ - p_) / (c * sizeof(*v.data()))) ||
          (T::RowsAtCompileTime > 0 && r != static_cast<size_t>(T::RowsAtCompileTime)) ||
          (T::ColsAtCompileTime > 0 && c != static_cast<size_t>(T::ColsAtCompileTime))) {
        ok_ = false;
        return;
      }
      v.resize(static_cast<long>(r), static_cast<long>(c));
      Bytes(v.data(), sizeof(*v.data()) * r * c);
    } else {
      ReadOther(v);
    }
  }
  void ReadOther(std::string& s) {
    size_t n = 0;
    if (!Count(&n, 1)) return;
    s.assign(reinterpret_cast<const char*>(p_), n);
    p_ += n;
  }
  template <class U, class A>
  void ReadOther(std::vector<U, A>& v) {
    size_t n = 0;
    if (!Count(&n, 1)) return;
    v.resize(n);
    if constexpr (state_detail::kBulk<U>) {
      Bytes(v.data(), sizeof(U) * n);
    } else {
      for (U& u : v) Read(u);
    }
  }
  template <class U, class A>
  void ReadOther(std::deque<U, A>& v) {
    size_t n = 0;
    if (!Count(&n, 1)) return;
    v.resize(n);
    for (U& u : v) Read(u);
  }
  template <class U, size_t N>
  void ReadOther(std::array<U, N>& v) {
    for (U& u : v) Read(u);
  }
  template <class U>
  void ReadOther(std::optional<U>& v) {
    bool has = false;
    Read(has);
    if (!ok_) return;
    if (!has) {
      v.reset();
      return;
    }
    if (!v) v.emplace();
    Read(*v);
  }
  template <class A, class B>
  void ReadOther(std::pair<A, B>& v) {
    Read(v.first);
    Read(v.second);
  }
  template <class K, class V, class C, class A>
  void ReadOther(std::map<K, V, C, A>& m) {
    size_t n = 0;
    if (!Count(&n, 1)) return;
    m.clear();
    for (size_t i = 0; i < n && ok_; ++i) {
      K k{};
      V val{};
      Read(k);
      Read(val);
      m.emplace(std::move(k), std::move(val));
    }
  }
  template <class T>
  void ReadOther(T&) {
    static_assert(sizeof(T) == 0, "this type cannot be restored as running state: give it a State(S&) visitor");
  }

  const unsigned char* p_;
  const unsigned char* end_;
  bool ok_ = true;
};

}  // namespace fathom

#endif  // FATHOM_STATE_H_

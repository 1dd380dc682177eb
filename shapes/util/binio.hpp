// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Little binary writer/reader for checkpoint and bed files. Values are written as their raw
/// bytes (doubles bit for bit, so a resumed run continues exactly); the reader checks every read
/// against the end of the buffer and names the source and the section on failure.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "shapes/types.hpp"

namespace interlock::binio {

struct FormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Writer {
 public:
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    buf_.append(p, sizeof(T));
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    buf_.append(s);
  }
  void vec3(const Vec3& v) { pod(v.x()), pod(v.y()), pod(v.z()); }
  void quat(const Quat& q) { pod(q.w()), pod(q.x()), pod(q.y()), pod(q.z()); }
  void mat3(const Mat3& m) {
    for (int k = 0; k < 9; ++k) pod(m.data()[k]);
  }
  template <class T>
  void podVec(const std::vector<T>& v) {
    podArray(v.data(), v.size());
  }
  /// n values at p, as podVec writes a vector of them (the count, then the bytes).
  template <class T>
  void podArray(const T* p, std::size_t n) {
    static_assert(std::is_trivially_copyable_v<T>);
    pod<std::uint64_t>(n);
    if (n) buf_.append(reinterpret_cast<const char*>(p), n * sizeof(T));
  }
  void vec3s(const std::vector<Vec3>& v) {
    pod<std::uint64_t>(v.size());
    for (const auto& x : v) vec3(x);
  }
  void quats(const std::vector<Quat>& v) {
    pod<std::uint64_t>(v.size());
    for (const auto& x : v) quat(x);
  }
  const std::string& bytes() const { return buf_; }
  std::string& bytes() { return buf_; }

 private:
  std::string buf_;
};

class Reader {
 public:
  Reader(const char* data, size_t n, std::string source) : p_(data), end_(data + n), src_(std::move(source)) {}
  /// Section name for error messages ("particles", "contact history", ...).
  void section(const char* s) { sec_ = s; }
  template <class T>
  T pod() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    if constexpr (std::is_same_v<T, bool>) {
      // A bool's byte must be 0 or 1: any other value read straight into a bool is undefined
      // behaviour (found by fuzzing), so it is refused as damage.
      const unsigned char b = static_cast<unsigned char>(*p_);
      if (b > 1) fail("a true/false field holds the byte " + std::to_string(b) + " (damaged file)");
      ++p_;
      return b == 1;
    } else {
      T v;
      std::memcpy(&v, p_, sizeof(T));
      p_ += sizeof(T);
      return v;
    }
  }
  std::string str() {
    const auto n = count(1);
    std::string s(p_, n);
    p_ += n;
    return s;
  }
  Vec3 vec3() {
    const double x = pod<double>(), y = pod<double>(), z = pod<double>();
    return Vec3(x, y, z);
  }
  Quat quat() {
    const double w = pod<double>(), x = pod<double>(), y = pod<double>(), z = pod<double>();
    return Quat(w, x, y, z);
  }
  Mat3 mat3() {
    Mat3 m;
    for (int k = 0; k < 9; ++k) m.data()[k] = pod<double>();
    return m;
  }
  template <class T>
  std::vector<T> podVec() {
    const auto n = count(sizeof(T));
    std::vector<T> v(n);
    if (n) std::memcpy(v.data(), p_, n * sizeof(T));
    p_ += n * sizeof(T);
    return v;
  }
  std::vector<Vec3> vec3s() {
    const auto n = count(24);
    std::vector<Vec3> v(n);
    for (auto& x : v) x = vec3();
    return v;
  }
  std::vector<Quat> quats() {
    const auto n = count(32);
    std::vector<Quat> v(n);
    for (auto& x : v) x = quat();
    return v;
  }
  bool atEnd() const { return p_ == end_; }
  /// Reads a length field and checks that `elem`-byte records of that many fit in what is left.
  std::uint64_t count(size_t elem) {
    const auto n = pod<std::uint64_t>();
    if (elem && n > static_cast<std::uint64_t>(end_ - p_) / elem)
      fail("a length field (" + std::to_string(n) + ") runs past the end of the data");
    return n;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw FormatError(src_ + ": " + what + " (section '" + sec_ + "')");
  }

 private:
  void need(size_t n) const {
    if (static_cast<size_t>(end_ - p_) < n)
      fail("file is truncated or not what it claims to be: needed " + std::to_string(n) +
           " more bytes, " + std::to_string(end_ - p_) + " left");
  }
  const char* p_;
  const char* end_;
  std::string src_;
  std::string sec_ = "header";
};

/// FNV-1a 64-bit over a byte string (checksum of a file's payload).
inline std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace interlock::binio

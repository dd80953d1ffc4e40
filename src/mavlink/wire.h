#pragma once
// Little-endian field access for MAVLink payloads, written with shifts so it is
// correct on any host byte order (compilers turn it into plain loads/stores on
// little-endian machines), plus helpers for char[N] text fields.
//
// Thread safety: pure functions.

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <type_traits>

namespace hilsim::mavlink {

// one field of a generated message, in XML order (see mavlink/messages.h)
struct FieldInfo {
  const char* name;
  const char* type;  // as in the XML, e.g. "float[4]", "char[16]", "uint8_t_mavlink_version"
  const char* units;  // "" when none
  std::uint16_t offset;  // in the payload, wire order
  std::uint8_t element_size;  // bytes of one element
  std::uint8_t array_len;  // 0 for a scalar
  bool extension;  // MAVLink 2 extension field (absent in v1)
};

namespace wire {

template <class T>
using unsigned_of_size_t =
    std::conditional_t<sizeof(T) == 1, std::uint8_t,
                       std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                          std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;

template <class T>
inline void put_le(std::uint8_t* p, T value) {
  static_assert(std::is_arithmetic_v<T>);
  using U = unsigned_of_size_t<T>;
  const U u = std::bit_cast<U>(value);
  for (std::size_t i = 0; i < sizeof(T); ++i) p[i] = static_cast<std::uint8_t>(u >> (8 * i));
}

template <class T>
inline T get_le(const std::uint8_t* p) {
  static_assert(std::is_arithmetic_v<T>);
  using U = unsigned_of_size_t<T>;
  U u = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) u = static_cast<U>(u | (static_cast<U>(p[i]) << (8 * i)));
  return std::bit_cast<T>(u);
}

// byte-sized arrays (char[N], uint8_t[N], int8_t[N]) are copied as they are
template <class T, std::size_t N>
inline void put_bytes(std::uint8_t* p, const std::array<T, N>& a) {
  static_assert(sizeof(T) == 1);
  std::memcpy(p, a.data(), N);
}
template <class T, std::size_t N>
inline void get_bytes(const std::uint8_t* p, std::array<T, N>& a) {
  static_assert(sizeof(T) == 1);
  std::memcpy(a.data(), p, N);
}

}  // namespace wire

// text of a char[N] field: up to the first NUL, or all N chars when there is none
template <std::size_t N>
inline std::string_view text_of(const std::array<char, N>& field) {
  const auto* end = std::find(field.begin(), field.end(), '\0');
  return std::string_view(field.data(), static_cast<std::size_t>(end - field.begin()));
}

// fills a char[N] field: at most N chars (no terminator when exactly N), rest zero.
// Returns false when text was longer than N and was cut.
template <std::size_t N>
inline bool set_text(std::array<char, N>& field, std::string_view text) {
  field.fill('\0');
  const std::size_t n = std::min(N, text.size());
  std::memcpy(field.data(), text.data(), n);
  return text.size() <= N;
}

}  // namespace hilsim::mavlink

#pragma once
// Test support: random field values for any generated message and a JSON view
// of its fields shared with the node-mavlink scripts in test/node/:
//   integers up to 32 bits -> number, 64-bit integers -> decimal string,
//   float/double -> hex string of the IEEE bits ("3f800000"),
//   char[N] -> string up to the first NUL, other arrays -> JSON arrays.

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "math/random.h"
#include "mavlink/wire.h"

namespace hilsim::mavlink::testing {

template <class T>
struct is_std_array : std::false_type {};
template <class T, std::size_t N>
struct is_std_array<std::array<T, N>> : std::true_type {};

inline std::string hex_bits(std::uint64_t bits, int digits) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%0*llx", digits, static_cast<unsigned long long>(bits));
  return buf;
}

template <class T>
nlohmann::json scalar_json(T v) {
  if constexpr (std::is_same_v<T, float>) {
    return hex_bits(std::bit_cast<std::uint32_t>(v), 8);
  } else if constexpr (std::is_same_v<T, double>) {
    return hex_bits(std::bit_cast<std::uint64_t>(v), 16);
  } else if constexpr (sizeof(T) == 8) {
    return std::to_string(v);
  } else {
    return static_cast<std::int64_t>(v);
  }
}

template <class V>
nlohmann::json value_json(const V& v) {
  if constexpr (is_std_array<V>::value) {
    if constexpr (std::is_same_v<typename V::value_type, char>) {
      return std::string(text_of(v));
    } else {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& e : v) a.push_back(scalar_json(e));
      return a;
    }
  } else {
    return scalar_json(v);
  }
}

template <class M>
nlohmann::json fields_json(const M& msg) {
  nlohmann::json j = nlohmann::json::object();
  msg.visit([&](const FieldInfo& info, const auto& value) { j[info.name] = value_json(value); });
  return j;
}

// random values over each type's full range, with some float specials
template <class T>
T random_scalar(Rng& rng) {
  const std::uint64_t r = rng.next_u64();
  if constexpr (std::is_floating_point_v<T>) {
    using U = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
    switch (r % 16) {
      case 0:
        return std::numeric_limits<T>::quiet_NaN();
      case 1:
        return -std::numeric_limits<T>::infinity();
      case 2:
        return static_cast<T>(-0.0);
      case 3:
        return std::numeric_limits<T>::denorm_min();
      case 4:
        return static_cast<T>(rng.uniform(-10.0, 10.0));
      default: {
        T v = std::bit_cast<T>(static_cast<U>(rng.next_u64()));
        return std::isnan(v) ? static_cast<T>(1.5) : v;
      }
    }
  } else {
    return static_cast<T>(r);
  }
}

template <class V>
void randomize_value(Rng& rng, V& v) {
  if constexpr (is_std_array<V>::value) {
    if constexpr (std::is_same_v<typename V::value_type, char>) {
      // printable ASCII, sometimes the full length without a terminator
      const std::size_t n = rng.next_u64() % (v.size() + 1);
      v.fill('\0');
      for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<char>(0x20 + rng.next_u64() % 95);
    } else {
      for (auto& e : v) e = random_scalar<typename V::value_type>(rng);
    }
  } else {
    v = random_scalar<V>(rng);
  }
}

template <class M>
M random_message(Rng& rng) {
  M msg;
  msg.visit([&](const FieldInfo&, auto& value) { randomize_value(rng, value); });
  return msg;
}

// zeroes the extension fields (what a MAVLink 1 receiver sees)
template <class M>
M without_extensions(M msg) {
  msg.visit([](const FieldInfo& info, auto& value) {
    if (info.extension) value = std::remove_reference_t<decltype(value)>{};
  });
  return msg;
}

inline bool is_nan_hex(const std::string& s) {
  if (s.size() == 8) {
    const auto b = static_cast<std::uint32_t>(std::stoul(s, nullptr, 16));
    return (b & 0x7F800000u) == 0x7F800000u && (b & 0x007FFFFFu) != 0;
  }
  if (s.size() == 16) {
    const auto b = static_cast<std::uint64_t>(std::stoull(s, nullptr, 16));
    return (b & 0x7FF0000000000000ull) == 0x7FF0000000000000ull && (b & 0x000FFFFFFFFFFFFFull) != 0;
  }
  return false;
}

// "" when equal (NaNs of any payload compare equal), else what differs
inline std::string json_diff(const nlohmann::json& expected, const nlohmann::json& actual,
                             const std::string& path = "") {
  if (expected.is_object()) {
    if (!actual.is_object()) return path + ": expected an object, got " + actual.dump();
    for (auto it = expected.begin(); it != expected.end(); ++it) {
      if (!actual.contains(it.key())) return path + "." + it.key() + ": missing";
      std::string d = json_diff(it.value(), actual.at(it.key()), path + "." + it.key());
      if (!d.empty()) return d;
    }
    if (actual.size() != expected.size()) return path + ": extra fields in " + actual.dump();
    return "";
  }
  if (expected.is_array()) {
    if (!actual.is_array() || actual.size() != expected.size()) {
      return path + ": expected " + expected.dump() + ", got " + actual.dump();
    }
    for (std::size_t i = 0; i < expected.size(); ++i) {
      std::string d = json_diff(expected[i], actual[i], path + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    return "";
  }
  if (expected == actual) return "";
  if (expected.is_string() && actual.is_string() && is_nan_hex(expected.get<std::string>()) &&
      is_nan_hex(actual.get<std::string>())) {
    return "";
  }
  return path + ": expected " + expected.dump() + ", got " + actual.dump();
}

}  // namespace hilsim::mavlink::testing

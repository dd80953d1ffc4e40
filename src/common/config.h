#pragma once
// Reading configuration from YAML with errors that name the file, the line,
// the key and what was expected. Every config in hilsim (vehicle presets,
// sensor settings, scenarios) is read through ConfigNode in one place and then
// lives as a plain struct with in-class defaults.
//
// Thread safety: a ConfigNode is a value; use one per thread.

#include <yaml-cpp/yaml.h>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hilsim {

// Thrown for any bad configuration; what() reads
//   "x500.yaml:12:3: key 'rotors[2].spin': expected 1 or -1, got 0"
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ConfigNode {
 public:
  // Loads a YAML file; throws ConfigError naming the file on I/O or syntax errors.
  static ConfigNode load_file(const std::string& path);
  // Parses YAML text; `source_name` stands in for the file name in messages.
  static ConfigNode load_string(const std::string& text, const std::string& source_name = "<string>");

  ConfigNode() = default;
  ConfigNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string path);

  bool defined() const { return node_.IsDefined() && !node_.IsNull(); }
  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }
  bool has(const std::string& key) const;
  std::size_t size() const { return node_.size(); }

  // child by key; a missing key gives an undefined node that still knows its path
  ConfigNode operator[](const std::string& key) const;
  ConfigNode operator[](std::size_t index) const;
  // a key that must be present
  ConfigNode required(const std::string& key) const;
  std::vector<std::string> keys() const;

  // scalar conversion; throws with the expected type named
  template <typename T>
  T as() const;
  // optional key with default, range-checked when min/max are given
  double get_double(const std::string& key, double fallback, double min, double max) const;
  double require_double(const std::string& key, double min, double max) const;
  long long get_int(const std::string& key, long long fallback, long long min, long long max) const;
  bool get_bool(const std::string& key, bool fallback) const;
  std::string get_string(const std::string& key, const std::string& fallback) const;
  // one of the allowed strings
  std::string get_choice(const std::string& key, const std::string& fallback,
                         const std::vector<std::string>& allowed) const;
  // a fixed-length list of numbers, e.g. a vector `[0.1, 0.2, 0.0]`
  std::vector<double> get_vector(const std::string& key, std::size_t length, const std::vector<double>& fallback) const;
  // check that every key of this map is in `allowed` (catches typos)
  void expect_keys(const std::vector<std::string>& allowed) const;

  // "file:line:col: key 'a.b'" — for callers composing their own errors
  std::string where() const;
  [[noreturn]] void fail(const std::string& what) const;
  const std::string& path() const { return path_; }
  const std::string& file() const;
  const YAML::Node& yaml() const { return node_; }

 private:
  std::string key_text(const YAML::Node& key) const;

  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
};

}  // namespace hilsim

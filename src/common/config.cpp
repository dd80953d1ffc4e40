#include "common/config.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace hilsim {
namespace {

std::string child_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string format_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

ConfigNode::ConfigNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

ConfigNode ConfigNode::load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return load_string(text.str(), path);
}

ConfigNode ConfigNode::load_string(const std::string& text, const std::string& source_name) {
  try {
    return ConfigNode(YAML::Load(text), std::make_shared<const std::string>(source_name), "");
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": YAML syntax error: " + e.msg);
  }
}

const std::string& ConfigNode::file() const {
  static const std::string unknown = "<config>";
  return file_ ? *file_ : unknown;
}

std::string ConfigNode::where() const {
  std::string out = file();
  // an undefined node has no mark; fall back to the file alone
  if (node_.IsDefined()) {
    const YAML::Mark mark = node_.Mark();
    if (mark.line >= 0) out += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
  }
  if (!path_.empty()) out += ": key '" + path_ + "'";
  return out;
}

void ConfigNode::fail(const std::string& what) const { throw ConfigError(where() + ": " + what); }

bool ConfigNode::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

ConfigNode ConfigNode::operator[](const std::string& key) const {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) fail("expected a map with key '" + key + "'");
  // a missing key in yaml-cpp is a "zombie" node that throws on most calls;
  // replace it with a plain undefined node that is safe to query
  const YAML::Node& self = node_;
  YAML::Node child = YAML::Node(YAML::NodeType::Undefined);
  if (self.IsMap()) {
    YAML::Node found = self[key];
    if (found.IsDefined()) child.reset(found);
  }
  return ConfigNode(child, file_, child_path(path_, key));
}

ConfigNode ConfigNode::operator[](std::size_t index) const {
  if (!node_.IsSequence()) fail("expected a list");
  if (index >= node_.size()) fail("index " + std::to_string(index) + " out of range");
  return ConfigNode(node_[index], file_, path_ + "[" + std::to_string(index) + "]");
}

ConfigNode ConfigNode::required(const std::string& key) const {
  ConfigNode child = (*this)[key];
  if (!child.defined()) {
    // report at the parent, which has a line number
    fail("missing required key '" + key + "'");
  }
  return child;
}

std::string ConfigNode::key_text(const YAML::Node& key) const {
  // a key that is a list or a map (YAML allows it) names nothing here
  if (!key.IsScalar()) ConfigNode(key, file_, path_).fail("a key must be a plain name, not a list or a map");
  return key.Scalar();
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_) out.push_back(key_text(kv.first));
  return out;
}

template <typename T>
T ConfigNode::as() const {
  if (!node_.IsScalar()) fail("expected a scalar value");
  try {
    return node_.as<T>();
  } catch (const YAML::Exception&) {
    if constexpr (std::is_same_v<T, bool>)
      fail("expected true or false, got '" + node_.Scalar() + "'");
    else if constexpr (std::is_floating_point_v<T>)
      fail("expected a number, got '" + node_.Scalar() + "'");
    else if constexpr (std::is_integral_v<T>)
      fail("expected an integer, got '" + node_.Scalar() + "'");
    else
      fail("cannot convert '" + node_.Scalar() + "'");
  }
}

template double ConfigNode::as<double>() const;
template float ConfigNode::as<float>() const;
template int ConfigNode::as<int>() const;
template long ConfigNode::as<long>() const;
template long long ConfigNode::as<long long>() const;
template unsigned ConfigNode::as<unsigned>() const;
template unsigned long ConfigNode::as<unsigned long>() const;
template bool ConfigNode::as<bool>() const;
template std::string ConfigNode::as<std::string>() const;

double ConfigNode::require_double(const std::string& key, double min, double max) const {
  ConfigNode child = required(key);
  const double v = child.as<double>();
  if (!std::isfinite(v) || v < min || v > max)
    child.fail("expected a number in [" + format_number(min) + ", " + format_number(max) + "], got " +
               format_number(v));
  return v;
}

double ConfigNode::get_double(const std::string& key, double fallback, double min, double max) const {
  if (!has(key)) return fallback;
  return require_double(key, min, max);
}

long long ConfigNode::get_int(const std::string& key, long long fallback, long long min, long long max) const {
  if (!has(key)) return fallback;
  ConfigNode child = (*this)[key];
  const long long v = child.as<long long>();
  if (v < min || v > max)
    child.fail("expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " +
               std::to_string(v));
  return v;
}

bool ConfigNode::get_bool(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  return (*this)[key].as<bool>();
}

std::string ConfigNode::get_string(const std::string& key, const std::string& fallback) const {
  if (!has(key)) return fallback;
  return (*this)[key].as<std::string>();
}

std::string ConfigNode::get_choice(const std::string& key, const std::string& fallback,
                                   const std::vector<std::string>& allowed) const {
  if (!has(key)) return fallback;
  ConfigNode child = (*this)[key];
  const std::string v = child.as<std::string>();
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    child.fail("expected one of {" + list + "}, got '" + v + "'");
  }
  return v;
}

std::vector<double> ConfigNode::get_vector(const std::string& key, std::size_t length,
                                           const std::vector<double>& fallback) const {
  if (!has(key)) return fallback;
  ConfigNode child = (*this)[key];
  if (!child.is_sequence() || child.size() != length)
    child.fail("expected a list of " + std::to_string(length) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < length; ++i) {
    const double v = child[i].as<double>();
    if (!std::isfinite(v)) child[i].fail("expected a finite number");
    out.push_back(v);
  }
  return out;
}

void ConfigNode::expect_keys(const std::vector<std::string>& allowed) const {
  if (!node_.IsMap()) {
    if (defined()) fail("expected a map");
    return;
  }
  for (const auto& kv : node_) {
    const std::string k = key_text(kv.first);
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      ConfigNode(kv.first, file_, child_path(path_, k)).fail("unknown key; allowed keys are {" + list + "}");
    }
  }
}

}  // namespace hilsim

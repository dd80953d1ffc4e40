#include "autopilot/parameters.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hilsim::autopilot {

namespace {

std::string format_value(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

}  // namespace

std::size_t ParameterSet::add(std::string name, float default_value, ParamType type, float min, float max,
                              std::string description) {
  if (name.empty() || name.size() > Parameter::kMaxNameLength) {
    throw std::invalid_argument("parameter name '" + name + "' must have 1 to 16 characters");
  }
  if (index_of(name) >= 0) throw std::invalid_argument("parameter '" + name + "' declared twice");
  if (!(min <= max)) throw std::invalid_argument("parameter '" + name + "': min > max");
  if (!(default_value >= min && default_value <= max)) {
    throw std::invalid_argument("parameter '" + name + "': default " + format_value(default_value) + " is outside [" +
                                format_value(min) + ", " + format_value(max) + "]");
  }
  if (type == ParamType::kInt32 && std::nearbyint(default_value) != default_value) {
    throw std::invalid_argument("parameter '" + name + "': INT32 default is not an integer");
  }
  Parameter p;
  p.name = std::move(name);
  p.value = default_value;
  p.type = type;
  p.min = min;
  p.max = max;
  p.default_value = default_value;
  p.description = std::move(description);
  params_.push_back(std::move(p));
  return params_.size() - 1;
}

const Parameter* ParameterSet::find(std::string_view name) const {
  const int i = index_of(name);
  return i < 0 ? nullptr : &params_[static_cast<std::size_t>(i)];
}

int ParameterSet::index_of(std::string_view name) const {
  for (std::size_t i = 0; i < params_.size(); ++i) {
    if (params_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

float ParameterSet::get(std::string_view name) const {
  const Parameter* p = find(name);
  if (!p) throw std::out_of_range("unknown parameter '" + std::string(name) + "'");
  return p->value;
}

bool ParameterSet::set(std::string_view name, double value, std::string* error) {
  const int i = index_of(name);
  auto fail = [&](const std::string& why) {
    if (error) *error = std::string(name) + ": " + why;
    return false;
  };
  if (i < 0) return fail("unknown parameter");
  Parameter& p = params_[static_cast<std::size_t>(i)];
  if (!std::isfinite(value)) return fail("value is not a finite number");
  if (p.type == ParamType::kInt32 && std::nearbyint(value) != value) {
    return fail(format_value(value) + " is not an integer");
  }
  // compare in float, as the value is stored
  const float v = static_cast<float>(value);
  if (v < p.min || v > p.max) {
    return fail(format_value(value) + " is outside [" + format_value(p.min) + ", " + format_value(p.max) + "]");
  }
  if (v == p.value) return true;
  p.value = v;
  notify(p);
  return true;
}

void ParameterSet::reset_to_defaults() {
  for (Parameter& p : params_) {
    if (p.value != p.default_value) {
      p.value = p.default_value;
      notify(p);
    }
  }
}

void ParameterSet::notify(const Parameter& p) {
  for (const auto& cb : callbacks_) cb(p);
}

void ParameterSet::load_string(const std::string& text, const std::string& source_name) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::string name, value_text, extra;
    if (!(fields >> name)) continue;  // blank or comment
    const std::string where = source_name + ":" + std::to_string(line_no) + ": ";
    if (!(fields >> value_text) || (fields >> extra)) {
      throw std::runtime_error(where + "expected 'NAME VALUE', got '" + line + "'");
    }
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(value_text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != value_text.size()) throw std::runtime_error(where + name + ": '" + value_text + "' is not a number");
    std::string error;
    if (!set(name, value, &error)) throw std::runtime_error(where + error);
  }
}

void ParameterSet::load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open parameter file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  load_string(buffer.str(), path);
}

std::string ParameterSet::to_string() const {
  std::ostringstream out;
  out << "# hilsim-autopilot parameters: NAME VALUE\n";
  for (const Parameter& p : params_) {
    out << p.name << ' ';
    if (p.type == ParamType::kInt32) {
      out << p.int_value();
    } else {
      out << format_value(p.value);
    }
    out << '\n';
  }
  return out.str();
}

void ParameterSet::save_file(const std::string& path) const {
  // written beside and renamed over: a crash or a full disk mid-write leaves
  // the old file whole, never half of the new one
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write parameter file");
    out << to_string();
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot replace the parameter file: " + why);
  }
}

}  // namespace hilsim::autopilot

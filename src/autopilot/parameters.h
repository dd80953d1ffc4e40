#pragma once
// ParameterSet: the autopilot's named parameters (gains, limits, timeouts)
// as PX4 exposes them over MAVLink's parameter protocol.
//
// An ordered list of {name (at most 16 characters, PX4 style, e.g. MC_ROLL_P,
// MPC_XY_VEL_MAX), value (float, as PARAM_VALUE carries it), type
// (MAV_PARAM_TYPE: REAL32 or INT32), min, max, default, description}.
// Indices are stable once the set is built (PARAM_VALUE param_index).
//
// set() validates the name, the range and, for INT32, that the value is an
// integer, then calls the change callbacks so the controllers pick up new
// gains at once. load_file / save_file read and write simple text lines
// "NAME VALUE" ('#' starts a comment); a bad line is reported with the file
// and line number.
//
// Hot path: nothing here is on it; controllers copy values into plain
// structs from the change callback.
// Thread safety: none; owned by the FlightController's thread.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace hilsim::autopilot {

// MAV_PARAM_TYPE values
enum class ParamType : std::uint8_t { kInt32 = 6, kReal32 = 9 };

struct Parameter {
  static constexpr std::size_t kMaxNameLength = 16;
  std::string name;
  float value = 0.0f;
  ParamType type = ParamType::kReal32;
  float min = 0.0f;
  float max = 0.0f;
  float default_value = 0.0f;
  std::string description;  // with the unit, e.g. "roll angle P gain (1/s)"

  int int_value() const { return static_cast<int>(value); }
};

class ParameterSet {
 public:
  using ChangeCallback = std::function<void(const Parameter&)>;

  // declare a parameter (at set-up); throws std::invalid_argument for a
  // duplicate or over-long name, min > max, or a default outside [min, max]
  std::size_t add(std::string name, float default_value, ParamType type, float min, float max, std::string description);

  std::size_t size() const { return params_.size(); }
  // throws std::out_of_range
  const Parameter& at(std::size_t index) const { return params_.at(index); }
  // null when unknown
  const Parameter* find(std::string_view name) const;
  // index of `name`, or -1
  int index_of(std::string_view name) const;
  // value of a declared parameter; throws std::out_of_range naming it when unknown
  float get(std::string_view name) const;

  // validate and apply; on failure returns false and writes why into *error
  // (e.g. "MC_ROLL_P: 50 is outside [0, 12]") and leaves the value unchanged
  bool set(std::string_view name, double value, std::string* error = nullptr);
  // back to the defaults (callbacks run for the changed ones)
  void reset_to_defaults();

  // called after every change, with the parameter as changed
  void on_change(ChangeCallback callback) { callbacks_.push_back(std::move(callback)); }

  // "NAME VALUE" lines; throws std::runtime_error "file:line: ..." for a bad
  // line, an unknown name or a value set() refuses
  void load_file(const std::string& path);
  void load_string(const std::string& text, const std::string& source_name = "<string>");
  // throws std::runtime_error when the file cannot be written
  void save_file(const std::string& path) const;
  std::string to_string() const;

 private:
  void notify(const Parameter& p);

  std::vector<Parameter> params_;
  std::vector<ChangeCallback> callbacks_;
};

}  // namespace hilsim::autopilot

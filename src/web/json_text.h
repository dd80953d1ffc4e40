#pragma once
// JSON text for the web view's answers and messages. Strings in them may
// come from outside -- a vehicle's STATUSTEXT, a world file's names, a
// request's own bytes -- and need not be UTF-8: those bytes are replaced
// (U+FFFD), where nlohmann::json's plain dump() would throw.
//
// Thread safety: a free function.

#include <nlohmann/json.hpp>
#include <string>

namespace hilsim::web {

inline std::string json_text(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace hilsim::web

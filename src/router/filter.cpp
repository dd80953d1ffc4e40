#include "router/filter.h"

#include <algorithm>
#include <stdexcept>

namespace hilsim::router {
namespace {

void insert_sorted(std::vector<std::uint32_t>& v, std::uint32_t id) {
  auto it = std::lower_bound(v.begin(), v.end(), id);
  if (it == v.end() || *it != id) v.insert(it, id);
}

bool contains(const std::vector<std::uint32_t>& v, std::uint32_t id) {
  return std::binary_search(v.begin(), v.end(), id);
}

std::vector<long> parse_number_list(const std::string& list, const std::string& what) {
  std::vector<long> out;
  std::size_t pos = 0;
  while (pos <= list.size()) {
    const std::size_t comma = list.find(',', pos);
    const std::string item = list.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    std::size_t used = 0;
    long v = 0;
    try {
      v = std::stol(item, &used, 10);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size())
      throw std::invalid_argument("filter: '" + what + "' expects a comma-separated list of numbers, got '" + list +
                                  "'");
    out.push_back(v);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}

}  // namespace

void Filter::allow_msgid(std::uint32_t id) { insert_sorted(allow_ids_, id); }
void Filter::block_msgid(std::uint32_t id) { insert_sorted(block_ids_, id); }
void Filter::allow_source(std::uint8_t sysid) {
  allow_src_.set(sysid);
  has_allow_src_ = true;
}
void Filter::block_source(std::uint8_t sysid) { block_src_.set(sysid); }

bool Filter::pass(std::uint32_t msgid, std::uint8_t src) const {
  if (block_src_.test(src)) return false;
  if (has_allow_src_ && !allow_src_.test(src)) return false;
  if (!block_ids_.empty() && contains(block_ids_, msgid)) return false;
  if (!allow_ids_.empty() && !contains(allow_ids_, msgid)) return false;
  return true;
}

bool Filter::empty() const { return allow_ids_.empty() && block_ids_.empty() && !has_allow_src_ && block_src_.none(); }

Filter Filter::from_config(const ConfigNode& node) {
  Filter f;
  if (!node.defined()) return f;
  node.expect_keys({"allow_msgids", "block_msgids", "allow_sources", "block_sources"});
  auto each = [&](const char* key, long lo, long hi, auto&& add) {
    const ConfigNode list = node[key];
    if (!list.defined()) return;
    if (!list.is_sequence()) list.fail("expected a list of numbers");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const long v = list[i].as<long>();
      if (v < lo || v > hi)
        list[i].fail("expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                     std::to_string(v));
      add(v);
    }
  };
  each("allow_msgids", 0, 0xFFFFFF, [&](long v) { f.allow_msgid(static_cast<std::uint32_t>(v)); });
  each("block_msgids", 0, 0xFFFFFF, [&](long v) { f.block_msgid(static_cast<std::uint32_t>(v)); });
  each("allow_sources", 1, 255, [&](long v) { f.allow_source(static_cast<std::uint8_t>(v)); });
  each("block_sources", 1, 255, [&](long v) { f.block_source(static_cast<std::uint8_t>(v)); });
  return f;
}

Filter Filter::parse(const std::string& text) {
  Filter f;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t semi = text.find(';', pos);
    const std::string part = text.substr(pos, semi == std::string::npos ? std::string::npos : semi - pos);
    const std::size_t eq = part.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("filter: expected KEY=LIST in '" + part +
                                  "' (keys: allow-msgid, block-msgid, allow-src, block-src)");
    const std::string key = part.substr(0, eq);
    const auto values = parse_number_list(part.substr(eq + 1), key);
    for (long v : values) {
      const bool is_src = key == "allow-src" || key == "block-src";
      if (is_src ? (v < 1 || v > 255) : (v < 0 || v > 0xFFFFFF))
        throw std::invalid_argument("filter: " + key + " value " + std::to_string(v) + " out of range");
      if (key == "allow-msgid")
        f.allow_msgid(static_cast<std::uint32_t>(v));
      else if (key == "block-msgid")
        f.block_msgid(static_cast<std::uint32_t>(v));
      else if (key == "allow-src")
        f.allow_source(static_cast<std::uint8_t>(v));
      else if (key == "block-src")
        f.block_source(static_cast<std::uint8_t>(v));
      else
        throw std::invalid_argument("filter: unknown key '" + key +
                                    "' (keys: allow-msgid, block-msgid, allow-src, block-src)");
    }
    if (semi == std::string::npos) break;
    pos = semi + 1;
  }
  return f;
}

std::string Filter::describe() const {
  if (empty()) return "none";
  std::string out;
  auto ids = [&](const char* label, const std::vector<std::uint32_t>& v) {
    if (v.empty()) return;
    out += out.empty() ? "" : "; ";
    out += label;
    for (std::size_t i = 0; i < v.size(); ++i) out += (i ? "," : "=") + std::to_string(v[i]);
  };
  auto srcs = [&](const char* label, const std::bitset<256>& b) {
    if (b.none()) return;
    out += out.empty() ? "" : "; ";
    out += label;
    bool first = true;
    for (int i = 0; i < 256; ++i)
      if (b.test(static_cast<std::size_t>(i))) {
        out += (first ? "=" : ",") + std::to_string(i);
        first = false;
      }
  };
  ids("allow-msgid", allow_ids_);
  ids("block-msgid", block_ids_);
  srcs("allow-src", allow_src_);
  srcs("block-src", block_src_);
  return out;
}

}  // namespace hilsim::router

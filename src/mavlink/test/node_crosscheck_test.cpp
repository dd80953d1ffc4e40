// Cross-check against node-mavlink, an independent implementation (npm,
// installed in test/node by scripts/setup.sh). Fails, never skips, when node or
// the npm packages are missing.
//   NodeEncodesHilsimDecodes: node-mavlink encodes all typed messages with
//     seeded random values (v1, v2, signed v2); hilsim parses, checks CRC and
//     signature, decodes and must get node's values.
//   HilsimEncodesNodeDecodes: the reverse, through node's splitter and parser.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mavlink/encoder.h"
#include "mavlink/messages.h"
#include "mavlink/parser.h"
#include "mavlink/signing.h"
#include "mavlink/test/message_json.h"
#include "mavlink/test/test_util.h"

namespace hilsim::mavlink {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace hilsim::mavlink::testing;

const SigningKey kKey{secret_from_passphrase("hilsim node cross-check"), 3};

fs::path work_dir() {
  const fs::path dir = fs::path(HILSIM_BINARY_DIR) / "mavlink_node_crosscheck";
  fs::create_directories(dir);
  return dir;
}

// runs a script of test/node with node; the test fails with node's message if it does not exit 0
void run_node(const std::string& script, const fs::path& in, const fs::path& out) {
  const fs::path node_dir = fs::path(HILSIM_SOURCE_DIR) / "test" / "node";
  ASSERT_TRUE(fs::exists(node_dir / "node_modules" / "node-mavlink"))
      << "test/node/node_modules is missing: run scripts/setup.sh (npm ci in test/node)";
  fs::remove(out);
  const fs::path log = out.string() + ".log";
  const std::string cmd = std::string("\"") + HILSIM_NODE_EXECUTABLE + "\" \"" + (node_dir / script).string() +
                          "\" \"" + in.string() + "\" \"" + out.string() + "\" > \"" + log.string() + "\" 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream log_in(log);
  const std::string output((std::istreambuf_iterator<char>(log_in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(rc, 0) << "command failed: " << cmd << "\n" << output;
  ASSERT_TRUE(fs::exists(out)) << script << " wrote no output";
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

void write_json(const fs::path& p, const json& j) {
  std::ofstream out(p);
  out << j.dump();
}

std::string key_hex() {
  std::string s = to_hex(kKey.secret);
  s.erase(std::remove(s.begin(), s.end(), ' '), s.end());
  return s;
}

TEST(NodeCrosscheck, NodeEncodesHilsimDecodes) {
  json request = {{"seed", 4242}, {"repeats", 8}, {"key_hex", key_hex()}, {"link_id", kKey.link_id}};
  request["messages"] = json::array();
  for_each_message_type([&](auto tag) {
    using M = typename decltype(tag)::type;
    request["messages"].push_back({{"name", M::kName}, {"msgid", M::kId}});
  });
  const fs::path in = work_dir() / "encode_request.json", out = work_dir() / "encode_result.json";
  write_json(in, request);
  run_node("encode.js", in, out);
  if (HasFatalFailure()) return;
  const json result = read_json(out);
  const json& cases = result.at("cases");

  SignatureVerifier verifier({kKey}, SignatureVerifier::Config{.require_signing = false});
  Parser parser;
  parser.set_signature_verifier(&verifier);
  std::size_t checked = 0, signed_count = 0, v1_count = 0, zero_len = 0;
  for (const json& c : cases) {
    const auto bytes = from_hex(c.at("frame_hex").get<std::string>());
    const std::string what = c.at("name").get<std::string>() + " v" + std::to_string(c.at("version").get<int>()) +
                             (c.at("signed").get<bool>() ? " signed" : "") + " " + c.at("frame_hex").get<std::string>();
    std::vector<Frame> frames;
    parser.feed(bytes.data(), bytes.size(), [&](const Frame& f) { frames.push_back(f); });
    ASSERT_EQ(frames.size(), 1u) << what;
    const Frame& f = frames[0];
    EXPECT_TRUE(f.crc_checked) << what;
    EXPECT_EQ(f.msgid, c.at("msgid").get<std::uint32_t>()) << what;
    EXPECT_EQ(f.version, c.at("version").get<int>()) << what;
    EXPECT_EQ(f.is_signed(), c.at("signed").get<bool>()) << what;
    EXPECT_EQ(f.sysid, c.at("sysid").get<int>()) << what;
    EXPECT_EQ(f.compid, c.at("compid").get<int>()) << what;
    EXPECT_EQ(f.seq, c.at("seq").get<int>()) << what;
    if (f.is_signed()) {
      EXPECT_EQ(signature_link_id(f), kKey.link_id) << what;
      ++signed_count;
    }
    v1_count += f.version == 1;
    zero_len += f.payload_len == 0;
    const bool typed =
        visit_message(f, [&](const auto& msg) { EXPECT_EQ(json_diff(c.at("fields"), fields_json(msg)), "") << what; });
    EXPECT_TRUE(typed) << what;
    ++checked;
  }
  // every message in every variant, each signature verified (a failure would have dropped the frame)
  std::size_t v1_messages = 0;
  for_each_message_type([&](auto tag) { v1_messages += decltype(tag)::type::kId < 256; });
  EXPECT_EQ(checked, (v1_messages + 2 * kTypedMessageCount) * 8 + kTypedMessageCount);
  EXPECT_EQ(v1_count, v1_messages * 8);
  EXPECT_EQ(signed_count, kTypedMessageCount * 8);
  EXPECT_EQ(verifier.counters().accepted, signed_count);
  EXPECT_EQ(parser.counters().crc_errors, 0u);
  EXPECT_EQ(parser.counters().signature_errors, 0u);
  EXPECT_EQ(parser.counters().garbage_bytes, 0u);
  // node-mavlink's all-zero frames come with len 0 (it drops the first byte too)
  EXPECT_EQ(zero_len, kTypedMessageCount);
}

TEST(NodeCrosscheck, HilsimEncodesNodeDecodes) {
  Rng rng(777);
  FrameSigner signer(kKey);
  std::uint64_t sign_ts = signing_timestamp_from_unix_us(1700000000ull * 1000000ull);
  struct Expected {
    std::string name;
    std::uint32_t msgid;
    int version;
    bool is_signed;
    std::uint8_t sysid, compid, seq, payload_len;
    json fields;
  };
  std::vector<Expected> expected;
  std::string stream_hex;
  std::uint8_t seq = 0;
  for_each_message_type([&](auto tag) {
    using M = typename decltype(tag)::type;
    for (int variant = 0; variant < 3; ++variant) {
      const int version = variant == 0 ? 1 : 2;
      const bool sign = variant == 2;
      if (version == 1 && M::kId >= 256) continue;
      for (int r = 0; r < 8; ++r) {
        const M msg = random_message<M>(rng);
        const auto sysid = static_cast<std::uint8_t>(1 + rng.next_u64() % 255);
        const auto compid = static_cast<std::uint8_t>(1 + rng.next_u64() % 255);
        ++seq;
        const Frame f =
            sign ? pack(msg, sysid, compid, seq, 2, signer, sign_ts++) : pack(msg, sysid, compid, seq, version);
        std::string h = to_hex(f.raw.data(), f.raw_len);
        h.erase(std::remove(h.begin(), h.end(), ' '), h.end());
        stream_hex += h;
        expected.push_back({M::kName, M::kId, version, sign, sysid, compid, seq, f.payload_len,
                            fields_json(version == 1 ? without_extensions(msg) : msg)});
      }
    }
  });
  const fs::path in = work_dir() / "decode_request.json", out = work_dir() / "decode_result.json";
  write_json(in, {{"key_hex", key_hex()}, {"frames_hex", stream_hex}});
  run_node("decode.js", in, out);
  if (HasFatalFailure()) return;
  const json result = read_json(out);
  EXPECT_EQ(result.at("invalid").get<int>(), 0);
  EXPECT_EQ(result.at("unknown").get<int>(), 0);
  EXPECT_EQ(result.at("crc_errors").get<int>(), 0);
  const json& packets = result.at("packets");
  ASSERT_EQ(packets.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const Expected& e = expected[i];
    const json& p = packets[i];
    const std::string what = e.name + " #" + std::to_string(i) + " v" + std::to_string(e.version);
    EXPECT_EQ(p.at("name").get<std::string>(), e.name) << what;
    EXPECT_EQ(p.at("msgid").get<std::uint32_t>(), e.msgid) << what;
    EXPECT_EQ(p.at("version").get<int>(), e.version) << what;
    EXPECT_EQ(p.at("sysid").get<int>(), e.sysid) << what;
    EXPECT_EQ(p.at("compid").get<int>(), e.compid) << what;
    EXPECT_EQ(p.at("seq").get<int>(), e.seq) << what;
    EXPECT_EQ(p.at("payload_len").get<int>(), e.payload_len) << what;
    EXPECT_EQ(p.at("signed").get<bool>(), e.is_signed) << what;
    if (e.is_signed) {
      EXPECT_TRUE(p.at("signature_ok").get<bool>()) << what;
    }
    EXPECT_EQ(json_diff(e.fields, p.at("fields")), "") << what;
  }
}

}  // namespace
}  // namespace hilsim::mavlink

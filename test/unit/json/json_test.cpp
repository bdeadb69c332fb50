// Every JSON writer of the project with strings that a hand-built writer gets wrong: control characters,
// quotes, backslashes, non-ASCII UTF-8 and bytes that are not UTF-8 at all. The text must parse back.

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "app/json/json_text.hpp"
#include "app/json/scip_reply_json.hpp"
#include "app/robogame-sim/experiments/output.hpp"

namespace robogame::json {
namespace {

// Every byte from 0x00 to 0x1f, quote, backslash, DEL, and UTF-8 of two, three and four bytes.
std::string awkward_text() {
  std::string s;
  for (char c = 0; c < 0x20; ++c) {
    s += c;
  }
  s += "\"\\\x7f";
  s += "\xc3\xa9 \xe6\x97\xa5 \xf0\x9f\x99\x82";  // é, 日, 🙂
  return s;
}

TEST(JsonText, ControlCharactersAreEscapedAndUtf8PassesThrough) {
  Object o;
  o["text"] = std::string(
                  "a\x01"
                  "b\n\t\"\\") +
              "\xc3\xa9";
  EXPECT_EQ(json_text(o), "{\"text\":\"a\\u0001b\\n\\t\\\"\\\\\xc3\xa9\"}");
  Object all;
  all[awkward_text()] = awkward_text();
  const std::string text = json_text(all, 2);
  for (const char c : text) {
    EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20 && c != '\n') << "raw control byte in " << text;
  }
  const Object back = Object::parse(text);
  EXPECT_EQ(back.at(awkward_text()).get<std::string>(), awkward_text());
}

// Policy: bytes that are not UTF-8 become U+FFFD; the writer does not throw, the rest is kept.
TEST(JsonText, InvalidUtf8IsReplacedNotThrown) {
  Object o;
  o["raw"] = std::string("ok \xff\xfe end \xc3");  // two stray bytes and a cut two-byte sequence
  std::string text;
  ASSERT_NO_THROW(text = json_text(o));
  const std::string replacement = "\xef\xbf\xbd";
  EXPECT_EQ(Object::parse(text).at("raw").get<std::string>(),
            "ok " + replacement + replacement + " end " + replacement);
}

// The simulator's summaries (train_*.json, adapt.json, play.json).
TEST(JsonText, SimulatorSummaryFilesTakeAnyString) {
  Object o;
  o["player"] = awkward_text() + "\x80";
  o["mean_psi"] = 0.25;
  o["sigma"] = std::nan("");  // a summary of no samples: null, not the invalid token nan
  const std::string text = sim::json_file_text(o);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  const Object back = Object::parse(text);
  EXPECT_EQ(back.at("player").get<std::string>(), awkward_text() + "\xef\xbf\xbd");
  EXPECT_DOUBLE_EQ(back.at("mean_psi").get<double>(), 0.25);
  EXPECT_TRUE(back.at("sigma").is_null());
}

void set(std::string_view text, char* chars, std::uint8_t& len) {
  std::memcpy(chars, text.data(), text.size());
  len = static_cast<std::uint8_t>(text.size());
}

// robogame-tool scip-decode: the strings are raw bytes of a capture, anything at all.
TEST(ScipReplyJson, RawBytesOfACaptureGiveValidJson) {
  namespace scip = protocol::scip;
  scip::Reply r;
  r.kind = scip::CommandKind::kInfo;
  set("VV\x01\x1b[0m\xff", r.echo_chars.data(), r.echo_len);
  set("0\x7f", r.status_chars.data(), r.status_len);
  set("VEND\n", r.info[0].key_chars.data(), r.info[0].key_len);
  set("Hokuyo \"\\\xc3\xa9\t", r.info[0].value_chars.data(), r.info[0].value_len);
  r.info[0].checksum_ok = false;
  r.info_count = 1;
  r.info_warnings = 1;
  r.error = scip::ReplyError::kTruncated;
  r.error_line = 2;
  const Object back = Object::parse(json_text(scip_reply_json(r)));
  EXPECT_EQ(back.at("echo").get<std::string>(), "VV\x01\x1b[0m\xef\xbf\xbd");
  EXPECT_EQ(back.at("command").get<std::string>(), "VV");
  EXPECT_EQ(back.at("status").get<std::string>(), "0\x7f");
  EXPECT_EQ(back.at("info").at("VEND\n").get<std::string>(), "Hokuyo \"\\\xc3\xa9\t");
  EXPECT_EQ(back.at("info_warnings").at(0).get<std::string>(), "VEND\n");
  EXPECT_EQ(back.at("error").get<std::string>(), "truncated");
  EXPECT_EQ(back.at("error_line").get<int>(), 2);
}

}  // namespace
}  // namespace robogame::json

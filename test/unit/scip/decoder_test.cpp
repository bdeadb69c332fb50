#include "firmware/protocol/scip/decoder.hpp"

#include <gtest/gtest.h>

#include <array>
#include <random>
#include <string>
#include <vector>

#include "firmware/protocol/scip/encoder.hpp"
#include "test/support/alloc_counter.hpp"

namespace robogame::protocol::scip {
namespace {

const std::string kRealVv =
    "VV\n00P\nVEND:Hokuyo Automatic Co.,Ltd.;[\nPROD:SOKUIKI Sensor URG-04LX;[\n"
    "FIRM:3.1.00(18/Jan./2007);`\nPROT:SCIP 2.0;N\nSERI:H0614967;V\n\n";
const std::string kRealPp =
    "PP\n00P\nMODL:URG-04LX(Hokuyo Automatic Co.,Ltd.);N\nDMIN:20;4\nDMAX:5600;_\nARES:1024;\\\n"
    "AMIN:44;7\nAMAX:725;o\nAFRT:384;6\nSCAN:600;e\n\n";

// Feeds `stream` in pieces of the given sizes (cycled) and collects every reply.
std::vector<Reply> decode(Decoder& d, const std::string& stream,
                          const std::vector<std::size_t>& pieces = {}) {
  std::vector<Reply> out;
  std::size_t pos = 0;
  std::size_t k = 0;
  while (pos < stream.size()) {
    std::size_t n =
        pieces.empty() ? stream.size() - pos : std::min(pieces[k++ % pieces.size()], stream.size() - pos);
    std::span<const char> rest(stream.data() + pos, n);
    while (!rest.empty()) {
      const auto r = d.feed(rest);
      rest = rest.subspan(r.consumed);
      if (r.reply_ready) {
        out.push_back(d.reply());
      }
    }
    pos += n;
  }
  if (d.finish()) {
    out.push_back(d.reply());
  }
  return out;
}

std::vector<Reply> decode(const std::string& stream, const std::vector<std::size_t>& pieces = {}) {
  Decoder d;
  return decode(d, stream, pieces);
}

std::string scan_reply(std::string_view echo, std::uint32_t ts, const std::vector<std::uint32_t>& ranges,
                       std::size_t chars = 3, std::string_view status = "99") {
  std::string buf(16384, '\0');
  ReplyWriter w(std::span<char>(buf.data(), buf.size()));
  w.echo(echo);
  w.status(status);
  w.timestamp(ts);
  w.data(ranges, chars);
  w.end();
  EXPECT_TRUE(w.ok());
  buf.resize(w.size());
  return buf;
}

std::vector<std::uint32_t> random_ranges(std::mt19937& rng, std::size_t n, std::uint32_t max = 5600) {
  std::uniform_int_distribution<std::uint32_t> dist(0, max);
  std::vector<std::uint32_t> v(n);
  for (auto& x : v) {
    x = dist(rng);
  }
  return v;
}

TEST(ScipDecoder, DecodesTheRealVvReplyExactly) {
  const auto replies = decode(kRealVv);
  ASSERT_EQ(replies.size(), 1U);
  const Reply& r = replies[0];
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.kind, CommandKind::kInfo);
  EXPECT_EQ(r.echo(), "VV");
  EXPECT_EQ(r.status(), "00");
  EXPECT_EQ(r.status_class, StatusClass::kOk);
  ASSERT_EQ(r.info_count, 5);
  EXPECT_EQ(r.info_warnings, 0);
  const std::array<std::pair<std::string_view, std::string_view>, 5> expect{{
      {"VEND", "Hokuyo Automatic Co.,Ltd."},
      {"PROD", "SOKUIKI Sensor URG-04LX"},
      {"FIRM", "3.1.00(18/Jan./2007)"},
      {"PROT", "SCIP 2.0"},
      {"SERI", "H0614967"},
  }};
  for (std::size_t i = 0; i < expect.size(); ++i) {
    EXPECT_EQ(r.info[i].key(), expect[i].first);
    EXPECT_EQ(r.info[i].value(), expect[i].second);
    EXPECT_TRUE(r.info[i].checksum_ok) << r.info[i].key();
  }
}

TEST(ScipDecoder, DecodesTheRealPpReplyExactly) {
  const auto replies = decode(kRealPp, {1});
  ASSERT_EQ(replies.size(), 1U);
  const Reply& r = replies[0];
  EXPECT_TRUE(r.ok());
  ASSERT_EQ(r.info_count, 8);
  EXPECT_EQ(r.find_info("MODL")->value(), "URG-04LX(Hokuyo Automatic Co.,Ltd.)");
  EXPECT_EQ(r.find_info("DMIN")->value(), "20");
  EXPECT_EQ(r.find_info("DMAX")->value(), "5600");
  EXPECT_EQ(r.find_info("ARES")->value(), "1024");
  EXPECT_EQ(r.find_info("AMIN")->value(), "44");
  EXPECT_EQ(r.find_info("AMAX")->value(), "725");
  EXPECT_EQ(r.find_info("AFRT")->value(), "384");
  EXPECT_EQ(r.find_info("SCAN")->value(), "600");
  EXPECT_EQ(r.find_info("XXXX"), nullptr);
  EXPECT_EQ(r.info_warnings, 0);
}

TEST(ScipDecoder, BadSeriChecksumIsOnlyAWarning) {
  std::string vv = kRealVv;
  vv.replace(vv.find("H0614967;V"), 10, "H0614967;W");
  Decoder d;
  const auto replies = decode(d, vv);
  ASSERT_EQ(replies.size(), 1U);
  EXPECT_TRUE(replies[0].ok());
  EXPECT_EQ(replies[0].info_warnings, 1);
  EXPECT_FALSE(replies[0].find_info("SERI")->checksum_ok);
  EXPECT_EQ(replies[0].find_info("SERI")->value(), "H0614967");
  EXPECT_TRUE(replies[0].find_info("PROT")->checksum_ok);
  EXPECT_EQ(d.counters().info_warnings, 1U);
}

TEST(ScipDecoder, DecodesAScip11SwitchReply) {
  const auto replies = decode("SCIP2.0\n0\n\n");
  ASSERT_EQ(replies.size(), 1U);
  EXPECT_TRUE(replies[0].ok());
  EXPECT_EQ(replies[0].echo(), "SCIP2.0");
  EXPECT_EQ(replies[0].status(), "0");
  EXPECT_EQ(replies[0].status_class, StatusClass::kScip1Ok);
}

TEST(ScipDecoder, DecodesMdAckAndScansWithRemainingCount) {
  std::mt19937 rng(1);
  const auto r1 = random_ranges(rng, 682);
  const auto r2 = random_ranges(rng, 682);
  const std::string stream = "MD0044072501002\n00P\n\n" + scan_reply("MD0044072501001", 1000, r1) +
                             scan_reply("MD0044072501000", 1100, r2);
  const auto replies = decode(stream);
  ASSERT_EQ(replies.size(), 3U);
  EXPECT_TRUE(replies[0].ok());
  EXPECT_FALSE(replies[0].is_scan());
  EXPECT_EQ(replies[0].status_class, StatusClass::kOk);
  EXPECT_EQ(replies[0].scan.remaining, 2);
  ASSERT_TRUE(replies[1].is_scan());
  EXPECT_EQ(replies[1].scan.first, 44);
  EXPECT_EQ(replies[1].scan.last, 725);
  EXPECT_EQ(replies[1].scan.remaining, 1);
  EXPECT_EQ(replies[1].timestamp, 1000U);
  EXPECT_EQ(std::vector<std::uint32_t>(replies[1].ranges().begin(), replies[1].ranges().end()), r1);
  ASSERT_TRUE(replies[2].is_scan());
  EXPECT_EQ(replies[2].scan.remaining, 0);
  EXPECT_EQ(replies[2].timestamp, 1100U);
  EXPECT_EQ(std::vector<std::uint32_t>(replies[2].ranges().begin(), replies[2].ranges().end()), r2);
}

TEST(ScipDecoder, EncodeThenDecodeRandomScansInRandomChunkings) {
  std::mt19937 rng(42);
  for (int round = 0; round < 200; ++round) {
    const bool three = (rng() % 3) != 0;
    const bool continuous = (rng() % 2) != 0;
    const std::uint16_t first = static_cast<std::uint16_t>(rng() % 300);
    const std::uint16_t last = static_cast<std::uint16_t>(first + rng() % 700);
    const std::uint16_t cluster = static_cast<std::uint16_t>(1 + rng() % 4);
    const std::size_t steps = static_cast<std::size_t>(last - first) + 1U;
    const std::size_t n = (steps + cluster - 1U) / cluster;
    const auto ranges = random_ranges(rng, n, three ? (1U << 18U) - 1U : 4095U);
    const std::uint32_t ts = static_cast<std::uint32_t>(rng() % kTimestampModulus);
    char echo[32];
    if (continuous) {
      std::snprintf(echo, sizeof echo, "M%c%04u%04u%02u0%02u", three ? 'D' : 'S', first, last, cluster,
                    static_cast<unsigned>(rng() % 100));
    } else {
      std::snprintf(echo, sizeof echo, "G%c%04u%04u%02u", three ? 'D' : 'S', first, last, cluster);
    }
    const std::string reply = scan_reply(echo, ts, ranges, three ? 3 : 2, continuous ? "99" : "00");
    std::vector<std::size_t> pieces;
    for (int i = 0; i < 8; ++i) {
      pieces.push_back(1 + rng() % 97);
    }
    const auto replies = decode(reply + reply, pieces);
    ASSERT_EQ(replies.size(), 2U) << "round " << round;
    for (const Reply& r : replies) {
      ASSERT_TRUE(r.is_scan()) << "round " << round << " error " << to_string(r.error);
      EXPECT_EQ(r.timestamp, ts);
      EXPECT_EQ(r.scan.cluster, cluster);
      ASSERT_EQ(std::vector<std::uint32_t>(r.ranges().begin(), r.ranges().end()), ranges)
          << "round " << round;
    }
  }
}

TEST(ScipDecoder, ValuesStraddlingLineBreaksAreJoined) {
  // 22 three-character values = 66 characters: the 22nd value is split 1 + 2 over the first line break.
  std::vector<std::uint32_t> ranges;
  for (std::uint32_t i = 0; i < 22; ++i) {
    ranges.push_back(1000 + i * 111);
  }
  const std::string reply = scan_reply("GD0000002101", 77, ranges, 3, "00");
  EXPECT_EQ(std::count(reply.begin(), reply.end(), '\n'), 6);  // echo, status, ts, 2 data lines, empty
  const auto replies = decode(reply);
  ASSERT_EQ(replies.size(), 1U);
  ASSERT_TRUE(replies[0].is_scan());
  EXPECT_EQ(std::vector<std::uint32_t>(replies[0].ranges().begin(), replies[0].ranges().end()), ranges);
}

TEST(ScipDecoder, OneBadDataChecksumLosesExactlyThatScan) {
  std::mt19937 rng(7);
  std::vector<std::vector<std::uint32_t>> scans;
  std::string stream;
  for (int i = 0; i < 5; ++i) {
    scans.push_back(random_ranges(rng, 682));
    stream += scan_reply("MD0044072501000", static_cast<std::uint32_t>(100 * i), scans.back());
  }
  // Corrupt one payload character of the 10th data line of the third scan.
  std::size_t pos = 0;
  for (int i = 0; i < 2; ++i) {
    pos = stream.find("MD0044072501000", pos) + 1;
  }
  pos = stream.find("MD0044072501000", pos);
  for (int line = 0; line < 3 + 10; ++line) {
    pos = stream.find('\n', pos) + 1;
  }
  stream[pos + 5] = stream[pos + 5] == '0' ? '1' : '0';
  for (std::size_t chunk : {std::size_t{1}, std::size_t{13}, std::size_t{4096}}) {
    Decoder d;
    const auto replies = decode(d, stream, {chunk});
    ASSERT_EQ(replies.size(), 5U);
    for (int i = 0; i < 5; ++i) {
      if (i == 2) {
        EXPECT_FALSE(replies[2].ok());
        EXPECT_EQ(replies[2].error, ReplyError::kBadDataChecksum);
        EXPECT_EQ(replies[2].error_line, 3 + 10);
        continue;
      }
      ASSERT_TRUE(replies[i].is_scan()) << i;
      EXPECT_EQ(replies[i].timestamp, static_cast<std::uint32_t>(100 * i));
      EXPECT_EQ(std::vector<std::uint32_t>(replies[i].ranges().begin(), replies[i].ranges().end()), scans[i]);
    }
    EXPECT_EQ(d.counters().scans, 4U);
    EXPECT_EQ(d.counters().rejected, 1U);
    EXPECT_EQ(d.counters().by_error[static_cast<std::size_t>(ReplyError::kBadDataChecksum)], 1U);
  }
}

TEST(ScipDecoder, BadStatusAndTimestampChecksumsRejectTheReply) {
  const std::vector<std::uint32_t> ranges(682, 1234);
  std::string bad_status = scan_reply("MD0044072501000", 5, ranges);
  bad_status[bad_status.find("99b") + 2] = 'c';
  std::string bad_ts = scan_reply("MD0044072501000", 5, ranges);
  const std::size_t ts_line = bad_ts.find("99b\n") + 4;
  bad_ts[ts_line + 4] = static_cast<char>(bad_ts[ts_line + 4] + 1);
  const std::string good = scan_reply("MD0044072501000", 6, ranges);
  const auto replies = decode(bad_status + good + bad_ts + good);
  ASSERT_EQ(replies.size(), 4U);
  EXPECT_EQ(replies[0].error, ReplyError::kBadStatusChecksum);
  EXPECT_TRUE(replies[1].is_scan());
  EXPECT_EQ(replies[2].error, ReplyError::kBadTimestampChecksum);
  EXPECT_TRUE(replies[3].is_scan());
}

TEST(ScipDecoder, KeepsErrorCodesAsRawValues) {
  std::vector<std::uint32_t> ranges(682, 1500);
  ranges[0] = 0;
  ranges[1] = 3;
  ranges[2] = 19;
  ranges[681] = 20;
  const auto replies = decode(scan_reply("MD0044072501000", 1, ranges));
  ASSERT_TRUE(replies.at(0).is_scan());
  EXPECT_EQ(replies[0].ranges_mm[0], 0U);
  EXPECT_EQ(range_error(replies[0].ranges_mm[1]), RangeError::kLowIntensity);
  EXPECT_EQ(range_error(replies[0].ranges_mm[2]), RangeError::kNotMeasurable);
  EXPECT_EQ(range_error(replies[0].ranges_mm[681]), RangeError::kNone);
}

TEST(ScipDecoder, ClassifiesStreamingStatuses) {
  const std::string stream = std::string("MD0044072501000\n50") + checksum("50") + "\n\n" +
                             "MD0044072501000\n98" + checksum("98") + "\n\n" + "MD0044072501000\n21" +
                             checksum("21") + "\n\n" + "MD0044072501000\n0E" + checksum("0E") + "\n\n";
  const auto replies = decode(stream);
  ASSERT_EQ(replies.size(), 4U);
  EXPECT_EQ(replies[0].status_class, StatusClass::kHardwareFault);
  EXPECT_EQ(replies[1].status_class, StatusClass::kResumed);
  EXPECT_EQ(replies[2].status_class, StatusClass::kStopped);
  EXPECT_EQ(replies[3].status_class, StatusClass::kCommandError);
  for (const Reply& r : replies) {
    EXPECT_TRUE(r.ok());  // well-formed replies: the status says what went wrong, not the decoder
    EXPECT_FALSE(r.is_scan());
  }
}

TEST(ScipDecoder, ResynchronisesAfterGarbageAndTruncation) {
  const std::vector<std::uint32_t> ranges(682, 2222);
  const std::string good = scan_reply("MD0044072501000", 9, ranges);
  std::string stream;
  stream += "\x01\xff\x80garbage";  // binary garbage glued to the next echo
  stream += good;
  stream += "noise line\nJUNK\n";  // printable garbage lines before an echo
  stream += good;
  stream += good.substr(0, 700);  // cut in the middle of a data line ...
  stream += "\n\n";               // ... and the link recovers
  stream += good;
  stream += "\n\n\n";              // stray empty lines
  stream += good.substr(0, 1000);  // truncated at the end of the input
  Decoder d;
  const auto replies = decode(d, stream, {17});
  ASSERT_EQ(replies.size(), 5U);
  EXPECT_TRUE(replies[0].is_scan());
  EXPECT_TRUE(replies[1].is_scan());
  EXPECT_FALSE(replies[2].ok());
  EXPECT_TRUE(replies[3].is_scan());
  EXPECT_EQ(replies[4].error, ReplyError::kTruncated);
  EXPECT_EQ(d.counters().scans, 3U);
  EXPECT_GE(d.counters().garbage_bytes, 10U);
  EXPECT_EQ(d.counters().reanchored, 1U);
  EXPECT_EQ(d.counters().stray_empty_lines, 3U);
}

TEST(ScipDecoder, RejectsOverlongLinesAndRecovers) {
  const std::vector<std::uint32_t> ranges(682, 3333);
  const std::string good = scan_reply("MD0044072501000", 9, ranges);
  std::string longline = "MD0044072501000\n99b\n";
  longline += std::string(5000, 'A') + "\n\n";
  for (std::size_t chunk : {std::size_t{1}, std::size_t{100}, std::size_t{10000}}) {
    Decoder d;
    const auto replies = decode(d, longline + good + std::string(300, 'x') + "\n\n" + good, {chunk});
    ASSERT_EQ(replies.size(), 4U);
    EXPECT_EQ(replies[0].error, ReplyError::kLineTooLong);
    EXPECT_TRUE(replies[1].is_scan());
    EXPECT_EQ(replies[2].error, ReplyError::kLineTooLong);
    EXPECT_TRUE(replies[3].is_scan());
  }
}

TEST(ScipDecoder, RejectsWrongStepCountAndBadCharacters) {
  std::vector<std::uint32_t> ranges(681, 1000);  // echo asks for 682
  auto replies = decode(scan_reply("MD0044072501000", 1, ranges));
  EXPECT_EQ(replies.at(0).error, ReplyError::kStepCountMismatch);
  // A character outside the alphabet with a checksum that matches anyway.
  std::string line = "0p0";
  std::string bad =
      "GD0000000001\n00P\n01Dh" + std::string(1, checksum("01Dh")) + "\n" + line + checksum(line) + "\n\n";
  replies = decode(bad);
  EXPECT_EQ(replies.at(0).error, ReplyError::kMalformedData);
  // Status 99 without a timestamp.
  replies = decode("MD0044072501000\n99b\n\n");
  EXPECT_EQ(replies.at(0).error, ReplyError::kMissingData);
  replies = decode("QT\n\n");
  EXPECT_EQ(replies.at(0).error, ReplyError::kMissingStatus);
  replies = decode("QT\n0000\n\n");
  EXPECT_EQ(replies.at(0).error, ReplyError::kMalformedStatus);
}

TEST(ScipDecoder, ClusteredScansHaveCeilingCount) {
  std::mt19937 rng(3);
  const auto ranges = random_ranges(rng, 228);  // 682 steps / 3, rounded up
  const auto replies = decode(scan_reply("MD0044072503000", 1, ranges));
  ASSERT_TRUE(replies.at(0).is_scan());
  EXPECT_EQ(replies[0].range_count, 228);
  EXPECT_EQ(replies[0].scan.cluster, 3);
}

TEST(ScipDecoder, DecodesWithoutAllocating) {
  std::mt19937 rng(5);
  const std::string stream = kRealVv + kRealPp + scan_reply("MD0044072501000", 1, random_ranges(rng, 682)) +
                             "\x01garbage\n" + std::string(500, 'z') + "\n\n";
  Decoder d;
  test::AllocationScope scope;
  std::span<const char> rest(stream.data(), stream.size());
  int replies = 0;
  while (!rest.empty()) {
    const auto r = d.feed(rest.first(std::min<std::size_t>(rest.size(), 33)));
    rest = rest.subspan(r.consumed);
    replies += r.reply_ready ? 1 : 0;
  }
  EXPECT_EQ(scope.allocations(), 0U);
  EXPECT_EQ(replies, 4);
}

}  // namespace
}  // namespace robogame::protocol::scip

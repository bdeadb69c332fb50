#include "firmware/protocol/scip/scip.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>

#include "firmware/protocol/scip/encoder.hpp"

namespace robogame::protocol::scip {
namespace {

TEST(ScipChecksum, MatchesTheDocumentedExamples) {
  EXPECT_EQ(checksum("Hokuyo"), 'o');
  EXPECT_EQ(checksum("00"), 'P');
  EXPECT_EQ(checksum("99"), 'b');
  EXPECT_EQ(checksum("DMAX:5600"), '_');
}

TEST(ScipValue, DecodesTheDocumentedExamples) {
  EXPECT_EQ(decode_value("CB"), 1234);
  EXPECT_EQ(decode_value("1Dh"), 5432);
  EXPECT_EQ(decode_value("m2@0"), 16000000);
  EXPECT_EQ(decode_value("0"), 0);
  EXPECT_EQ(decode_value(""), -1);
  EXPECT_EQ(decode_value("12345"), -1);
  EXPECT_EQ(decode_value("1p"), -1);  // 'p' = 0x70 is outside the alphabet
  EXPECT_EQ(decode_value("/0"), -1);
}

TEST(ScipValue, EncodeIsTheInverseOfDecode) {
  std::array<char, 3> buf{};
  for (std::uint32_t v = 0; v < (1U << 18U); v += 7) {
    ASSERT_TRUE(encode_value(v, buf));
    ASSERT_EQ(decode_value(std::string_view(buf.data(), 3)), static_cast<std::int32_t>(v));
  }
  EXPECT_FALSE(encode_value(1U << 18U, buf));
  std::array<char, 2> two{};
  EXPECT_TRUE(encode_value(4095, two));
  EXPECT_FALSE(encode_value(4096, two));
}

TEST(ScipStatus, ClassifiesEveryRange) {
  EXPECT_EQ(classify_status("00"), StatusClass::kOk);
  EXPECT_EQ(classify_status("99"), StatusClass::kScanData);
  EXPECT_EQ(classify_status("98"), StatusClass::kResumed);
  EXPECT_EQ(classify_status("50"), StatusClass::kHardwareFault);
  EXPECT_EQ(classify_status("97"), StatusClass::kHardwareFault);
  EXPECT_EQ(classify_status("21"), StatusClass::kStopped);
  EXPECT_EQ(classify_status("49"), StatusClass::kStopped);
  EXPECT_EQ(classify_status("01"), StatusClass::kCommandError);
  EXPECT_EQ(classify_status("20"), StatusClass::kCommandError);
  EXPECT_EQ(classify_status("0E"), StatusClass::kCommandError);
  EXPECT_EQ(classify_status("0"), StatusClass::kScip1Ok);
  EXPECT_EQ(classify_status("E"), StatusClass::kScip1Error);
  EXPECT_TRUE(is_success(StatusClass::kScanData));
  EXPECT_FALSE(is_success(StatusClass::kResumed));
}

TEST(ScipRangeError, KeepsTheReasonOfCodesBelow20) {
  EXPECT_EQ(range_error(20), RangeError::kNone);
  EXPECT_EQ(range_error(0), RangeError::kPossiblyFar);
  EXPECT_EQ(range_error(3), RangeError::kLowIntensity);
  EXPECT_EQ(range_error(6), RangeError::kPossiblyAt5700);
  EXPECT_EQ(range_error(16), RangeError::kPossiblyAt4096);
  EXPECT_EQ(range_error(19), RangeError::kNotMeasurable);
  EXPECT_EQ(range_error(8), RangeError::kOther);
}

TEST(ScipTimestamp, UnwrapsThe24BitCounter) {
  TimestampUnwrapper u;
  EXPECT_EQ(u.unwrap(kTimestampModulus - 50), kTimestampModulus - 50);
  EXPECT_EQ(u.unwrap(kTimestampModulus - 1), kTimestampModulus - 1);
  EXPECT_EQ(u.unwrap(49), std::int64_t{kTimestampModulus} + 49);
  EXPECT_EQ(u.unwrap(149), std::int64_t{kTimestampModulus} + 149);
  // A sample from just before the wrap, arriving late, maps back below the modulus.
  EXPECT_EQ(u.unwrap(kTimestampModulus - 10), kTimestampModulus - 10);
  u.reset();
  EXPECT_EQ(u.unwrap(5), 5);
}

TEST(ScipEncoder, EncodesCommands) {
  std::array<char, 40> out{};
  std::size_t n = encode_command("QT", "", out);
  EXPECT_EQ(std::string(out.data(), n), "QT\n");
  n = encode_command("VV", "abc_1", out);
  EXPECT_EQ(std::string(out.data(), n), "VV;abc_1\n");
  EXPECT_EQ(encode_command("VV", "bad;tag", out), 0U);
  EXPECT_EQ(encode_command("VV", "12345678901234567", out), 0U);  // 17 characters
  ScanCommand md;
  md.first = 44;
  md.last = 725;
  md.cluster = 1;
  n = encode_scan_command(md, "", out);
  EXPECT_EQ(std::string(out.data(), n), "MD0044072501000\n");
  ScanCommand gs;
  gs.continuous = false;
  gs.three_char = false;
  gs.first = 0;
  gs.last = 768;
  gs.cluster = 3;
  n = encode_scan_command(gs, "t", out);
  EXPECT_EQ(std::string(out.data(), n), "GS0000076803;t\n");
  md.first = 800;
  EXPECT_EQ(encode_scan_command(md, "", out), 0U);  // first > last
  std::array<char, 5> tiny{};
  EXPECT_EQ(encode_command("SCIP2.0", "", tiny), 0U);
}

TEST(ScipEncoder, WritesTheRealPpReplyByteForByte) {
  std::array<char, 512> out{};
  ReplyWriter w(out);
  w.echo("PP");
  w.status("00");
  w.info("MODL", "URG-04LX(Hokuyo Automatic Co.,Ltd.)");
  w.info("DMIN", "20");
  w.info("DMAX", "5600");
  w.info("ARES", "1024");
  w.info("AMIN", "44");
  w.info("AMAX", "725");
  w.info("AFRT", "384");
  w.info("SCAN", "600");
  w.end();
  ASSERT_TRUE(w.ok());
  EXPECT_EQ(std::string(w.written().data(), w.size()),
            "PP\n00P\nMODL:URG-04LX(Hokuyo Automatic Co.,Ltd.);N\nDMIN:20;4\nDMAX:5600;_\nARES:1024;\\\n"
            "AMIN:44;7\nAMAX:725;o\nAFRT:384;6\nSCAN:600;e\n\n");
}

TEST(ScipEncoder, FailsCleanlyWhenTheBufferIsFull) {
  std::array<char, 8> out{};
  ReplyWriter w(out);
  EXPECT_TRUE(w.echo("MD"));
  EXPECT_FALSE(w.echo("0044072501000"));
  EXPECT_FALSE(w.ok());
  EXPECT_FALSE(w.end());
  EXPECT_EQ(w.size(), 3U);
}

}  // namespace
}  // namespace robogame::protocol::scip

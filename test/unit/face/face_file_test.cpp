// The face file's parser: the shipped file, and one error line per problem naming its line.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "app/face/face_file.hpp"

namespace robogame::face_file {
namespace {

const std::string kRowOn(16, '#');
const std::string kRowOff(16, '.');

// A small valid file: one expression `plain` for every situation.
std::string minimal(const std::string& frame_rows) {
  std::string s = "robogame-face 1\nexpression plain loop\nframe 100\n" + frame_rows;
  for (const char* sit :
       {"roaming", "person_found", "offering", "ball_taken", "evaluating_close", "evaluating_far",
        "ball_returned", "period_lost", "player_lost", "fault", "paused"}) {
    s += std::string("map ") + sit + " plain\n";
  }
  return s;
}

std::string rows(int n, const std::string& row) {
  std::string s;
  for (int i = 0; i < n; ++i) {
    s += row + "\n";
  }
  return s;
}

TEST(FaceFile, TheShippedFileIsValidAndMapsEverySituation) {
  face::FaceTable t;
  const auto errors = parse_face_text(builtin_face_text(), t);
  for (const auto& e : errors) {
    ADD_FAILURE() << format_error(kBuiltinName, e);
  }
  EXPECT_EQ(t.version, 1U);
  EXPECT_EQ(t.expression_count, 11);
  EXPECT_EQ(t.name_of(t.expression_of[static_cast<std::size_t>(face::Situation::kRoaming)]), "looking");
  EXPECT_EQ(t.event_hold_ms, 2000);
}

TEST(FaceFile, TheBuiltInCopyIsTheShippedFile) {
  std::ifstream in(std::string(ROBOGAME_SOURCE_DIR) + "/config/face.txt", std::ios::binary);
  ASSERT_TRUE(in);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(file, std::string(builtin_face_text()));
}

TEST(FaceFile, RowsBecomeBitsLeftColumnLowest) {
  face::FaceTable t;
  const std::string first = "#..............#";
  ASSERT_TRUE(parse_face_text(minimal(first + "\n" + rows(7, kRowOff)), t).empty());
  EXPECT_EQ(t.expressions[0].frames[0].bitmap[0], 0x8001);
  EXPECT_EQ(t.expressions[0].frames[0].hold_ms, 100);
  EXPECT_EQ(render(t.expressions[0].frames[0].bitmap), first + "\n" + rows(7, kRowOff));
}

TEST(FaceFile, ARowOfTheWrongWidthIsNamedWithItsLine) {
  face::FaceTable t;
  const auto errors = parse_face_text(minimal(rows(3, kRowOn) + "###\n" + rows(4, kRowOn)), t);
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_EQ(errors[0].line, 7U);
  EXPECT_EQ(format_error("face.txt", errors[0]),
            "face.txt:7: row 4 has 3 columns, a frame is 8 rows of 16 columns");
}

TEST(FaceFile, AFrameWithTooFewRowsIsNamedAtItsFrameLine) {
  face::FaceTable t;
  const auto errors = parse_face_text(minimal(rows(7, kRowOn)), t);
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_EQ(errors[0].line, 3U);
  EXPECT_NE(errors[0].message.find("frame has 7 rows"), std::string::npos) << errors[0].message;
}

TEST(FaceFile, ABadCharacterIsNamedWithLineAndColumn) {
  face::FaceTable t;
  const auto errors = parse_face_text(minimal(rows(1, kRowOn) + "....x...........\n" + rows(6, kRowOn)), t);
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_EQ(format_error("face.txt", errors[0]),
            "face.txt:5: bad character 'x' in column 5 of row 2 (a row is '#' on and '.' off)");
}

TEST(FaceFile, AnUnknownExpressionOrSituationIsNamed) {
  face::FaceTable t;
  std::string text = minimal(rows(8, kRowOn));
  text.replace(text.find("map fault plain"), 15, "map fault frown");
  text += "map dancing plain\n";
  const auto errors = parse_face_text(text, t);
  ASSERT_EQ(errors.size(), 2U);
  EXPECT_EQ(errors[0].line, 21U);
  EXPECT_EQ(errors[0].message, "unknown expression 'frown' for situation 'fault'");
  EXPECT_EQ(errors[1].line, 23U);
  EXPECT_NE(errors[1].message.find("unknown situation 'dancing'"), std::string::npos);
}

TEST(FaceFile, EveryProblemIsReportedOnce) {
  face::FaceTable t;
  const std::string text =
      "robogame-face 2\n"      // 1: unknown version
      "event_hold_ms 5\n"      // 2: out of range
      "expression a-b loop\n"  // 3: bad name (its frame raises nothing)
      "frame 100\n" +
      rows(8, kRowOn) +            // 4-12
      "expression ok sometimes\n"  // 13: neither loop nor once
      "wiggle\n"                   // 14: unknown line
      "map roaming ok\n";          // 15: unknown expression (ok was refused)
  const auto errors = parse_face_text(text, t);
  std::vector<std::uint32_t> lines;
  for (const auto& e : errors) {
    lines.push_back(e.line);
  }
  // ... and ten situations without a map line, reported at the last line.
  const std::vector<std::uint32_t> expected = {1, 2, 3, 13, 14, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15};
  EXPECT_EQ(lines, expected);
}

TEST(FaceFile, AnUnreadableFileIsOneError) {
  face::FaceTable t;
  const auto errors = load_face_file("/nonexistent/face.txt", t);
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_EQ(format_error("/nonexistent/face.txt", errors[0]),
            "/nonexistent/face.txt: cannot read the face file: No such file or directory");
}

}  // namespace
}  // namespace robogame::face_file

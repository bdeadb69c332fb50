// Reading text files plain and gzip-compressed (LineReader), and the table loaders on .gz files.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app/recordings/line_reader.hpp"
#include "app/recordings/recordings.hpp"

namespace robogame::recordings {
namespace {

namespace fs = std::filesystem;

// A folder of its own under the test's temporary directory, removed at the end of the test.
class TempFolder {
 public:
  TempFolder() {
    const testing::TestInfo* info = testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::path(testing::TempDir()) / (std::string("robogame-lines-") + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempFolder() { fs::remove_all(path_); }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

void write_plain(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

void write_gzip(const std::string& path, const std::string& text) {
  gzFile f = gzopen(path.c_str(), "wb9");
  ASSERT_NE(f, nullptr) << path;
  ASSERT_EQ(gzwrite(f, text.data(), static_cast<unsigned>(text.size())), static_cast<int>(text.size()));
  ASSERT_EQ(gzclose(f), Z_OK);
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Every line of `path`; fails the test on an error.
std::vector<std::string> read_all(const std::string& path) {
  LineReader reader;
  std::string error;
  std::vector<std::string> lines;
  EXPECT_TRUE(reader.open(path, error)) << error;
  std::string line;
  while (reader.next(line, error)) {
    lines.push_back(line);
    EXPECT_EQ(reader.line_number(), static_cast<int>(lines.size()));
  }
  EXPECT_TRUE(error.empty()) << error;
  EXPECT_FALSE(reader.failed());
  return lines;
}

// Numbered lines long enough that the compressed stream spans several reads.
std::string many_lines(int count) {
  std::string text;
  for (int i = 0; i < count; ++i) {
    text += std::to_string(i) + ",0.125,-2.5,laser," + std::to_string(i * 7 % 1000) + "\n";
  }
  return text;
}

TEST(LineReader, ReadsPlainAndGzipFilesAlike) {
  TempFolder dir;
  // CRLF and LF endings, an empty line, a line longer than the read buffer, no line end at the close.
  const std::string long_line(200 * 1024, 'x');
  const std::string text = "# header\r\nfirst,1\n\nsecond,2\r\n" + long_line + "\nlast,3";
  const std::vector<std::string> expected{"# header", "first,1", "", "second,2", long_line, "last,3"};
  write_plain(dir.file("table.csv"), text);
  write_gzip(dir.file("table.csv.gz"), text);
  EXPECT_EQ(read_all(dir.file("table.csv")), expected);
  EXPECT_EQ(read_all(dir.file("table.csv.gz")), expected);
}

TEST(LineReader, EmptyFilesAndAFinalLineEnd) {
  TempFolder dir;
  write_plain(dir.file("empty.csv"), "");
  write_gzip(dir.file("empty.csv.gz"), "");
  write_gzip(dir.file("one.csv.gz"), "only\n");
  EXPECT_TRUE(read_all(dir.file("empty.csv")).empty());
  EXPECT_TRUE(read_all(dir.file("empty.csv.gz")).empty());
  EXPECT_EQ(read_all(dir.file("one.csv.gz")), std::vector<std::string>{"only"});
}

TEST(LineReader, AMissingFileIsNamed) {
  TempFolder dir;
  LineReader reader;
  std::string error;
  const std::string path = dir.file("missing.csv.gz");
  EXPECT_FALSE(reader.open(path, error));
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("No such file"), std::string::npos) << error;
}

TEST(LineReader, AGzNameOnSomethingElseIsRefusedAtOpen) {
  TempFolder dir;
  write_plain(dir.file("plain.csv.gz"), "1,2,3\n");
  write_plain(dir.file("zero.csv.gz"), "");
  for (const std::string name : {"plain.csv.gz", "zero.csv.gz"}) {
    LineReader reader;
    std::string error;
    EXPECT_FALSE(reader.open(dir.file(name), error)) << name;
    EXPECT_NE(error.find(dir.file(name)), std::string::npos) << error;
    EXPECT_NE(error.find("not gzip data"), std::string::npos) << error;
  }
}

TEST(LineReader, ATruncatedGzipFileIsAnErrorNamingTheFile) {
  TempFolder dir;
  const std::string text = many_lines(20000);
  write_gzip(dir.file("whole.csv.gz"), text);
  const std::string whole = read_bytes(dir.file("whole.csv.gz"));
  // Cut in the middle of the data, and just before the trailer (the data complete, its check missing).
  for (const std::size_t keep : {whole.size() / 2, whole.size() - 4}) {
    write_plain(dir.file("cut.csv.gz"), whole.substr(0, keep));
    LineReader reader;
    std::string error;
    ASSERT_TRUE(reader.open(dir.file("cut.csv.gz"), error)) << error;
    std::string line;
    int lines = 0;
    while (reader.next(line, error)) {
      ++lines;
    }
    EXPECT_LE(lines, 20000);
    EXPECT_TRUE(reader.failed());
    EXPECT_NE(error.find(dir.file("cut.csv.gz")), std::string::npos) << error;
    EXPECT_NE(error.find("truncated or corrupt gzip data"), std::string::npos) << error;
    EXPECT_NE(error.find("line " + std::to_string(lines + 1)), std::string::npos) << error;
    // Once failed, the reader stays at its end.
    EXPECT_FALSE(reader.next(line, error));
    EXPECT_TRUE(error.empty()) << error;
  }
}

TEST(LineReader, CorruptGzipDataIsAnErrorNamingTheFile) {
  TempFolder dir;
  write_gzip(dir.file("whole.csv.gz"), many_lines(20000));
  std::string bytes = read_bytes(dir.file("whole.csv.gz"));
  for (std::size_t i = bytes.size() / 3; i < bytes.size() / 3 + 16; ++i) {
    bytes[i] = static_cast<char>(bytes[i] ^ 0x5a);
  }
  write_plain(dir.file("bad.csv.gz"), bytes);
  LineReader reader;
  std::string error;
  ASSERT_TRUE(reader.open(dir.file("bad.csv.gz"), error)) << error;
  std::string line;
  while (reader.next(line, error)) {
    // read up to the damage
  }
  EXPECT_TRUE(reader.failed());
  EXPECT_NE(error.find(dir.file("bad.csv.gz")), std::string::npos) << error;
  // Damage shows as bad data or as a stream that does not end where the file does.
  EXPECT_NE(error.find("corrupt gzip data"), std::string::npos) << error;
}

TEST(LineReader, TablesLoadFromGzipFiles) {
  TempFolder dir;
  write_gzip(dir.file("gt.csv.gz"), "# t,id,x,y\n1.0,7,0.5,-0.25\n1.5,8,1.0,2.0\n");
  write_gzip(dir.file("odometry.csv.gz"), "0.0,0,0,0\n1.0,1,0,0\n");
  std::vector<PositionRow> rows;
  std::string error;
  ASSERT_TRUE(load_positions(dir.file("gt.csv.gz"), rows, error)) << error;
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_EQ(rows[1].id, 8);
  EXPECT_DOUBLE_EQ(rows[1].y, 2.0);
  OdometryTable odometry;
  ASSERT_TRUE(odometry.load(dir.file("odometry.csv.gz"), error)) << error;
  EXPECT_DOUBLE_EQ(odometry.at(0.5)->position.x, 0.5);

  const std::string whole = read_bytes(dir.file("gt.csv.gz"));
  write_plain(dir.file("cut.csv.gz"), whole.substr(0, whole.size() - 6));
  EXPECT_FALSE(load_positions(dir.file("cut.csv.gz"), rows, error));
  EXPECT_NE(error.find(dir.file("cut.csv.gz")), std::string::npos) << error;
  EXPECT_FALSE(odometry.load(dir.file("cut.csv.gz"), error));
  EXPECT_NE(error.find("truncated or corrupt gzip data"), std::string::npos) << error;
}

}  // namespace
}  // namespace robogame::recordings

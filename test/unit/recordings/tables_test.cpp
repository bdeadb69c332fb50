// The small CSV tables that go with a laser recording: odometry (t,x,y,heading) and positions (t,id,x,y,...).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "app/recordings/recordings.hpp"
#include "firmware/core/angles.hpp"

namespace robogame::recordings {
namespace {

// A file in the test's temporary directory holding `text`, removed at the end of the test.
class TempCsv {
 public:
  explicit TempCsv(const std::string& text) {
    char name[] = "/tmp/robogame-table-XXXXXX";
    const int fd = mkstemp(name);
    if (fd < 0) {
      ADD_FAILURE() << "mkstemp failed";
      return;
    }
    path_ = name;
    const auto written = write(fd, text.data(), text.size());
    EXPECT_EQ(written, static_cast<ssize_t>(text.size()));
    close(fd);
  }
  ~TempCsv() { std::remove(path_.c_str()); }
  TempCsv(const TempCsv&) = delete;
  TempCsv& operator=(const TempCsv&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

TEST(OdometryTable, InterpolatesTheShortWayAndHoldsAtTheEnds) {
  const TempCsv csv("# t,x,y,heading\n0,0,0,3.0\n\n1,1,2,-3.0\r\n");
  OdometryTable table;
  std::string error;
  ASSERT_TRUE(table.load(csv.path(), error)) << error;
  const auto mid = table.at(0.5);
  ASSERT_TRUE(mid.has_value());
  EXPECT_DOUBLE_EQ(mid->position.x, 0.5);
  EXPECT_DOUBLE_EQ(mid->position.y, 1.0);
  // 3.0 to -3.0 the short way passes through pi, not through 0.
  EXPECT_NEAR(std::abs(mid->heading), core::kPi, 1e-9);
  EXPECT_DOUBLE_EQ(table.at(-1.0)->position.x, 0.0);
  EXPECT_DOUBLE_EQ(table.at(9.0)->position.y, 2.0);
}

TEST(OdometryTable, NamesTheBadLine) {
  struct Case {
    const char* text;
    const char* fragment;
  };
  const std::vector<Case> cases = {
      {"0,0,0,0\n1,0,0\n", "line 2: expected t,x,y,heading"},
      {"0,0,0,0\n# note\n1,0,x,0\n", "line 3: expected t,x,y,heading"},
      {"0,0,0,0\n1,0,nan,0\n", "line 2: expected t,x,y,heading"},
      {"2,0,0,0\n1,0,0,0\n", "line 2: time goes backwards"},
  };
  for (const Case& c : cases) {
    const TempCsv csv(c.text);
    OdometryTable table;
    std::string error;
    EXPECT_FALSE(table.load(csv.path(), error)) << c.text;
    EXPECT_NE(error.find(c.fragment), std::string::npos) << error;
    EXPECT_NE(error.find(csv.path()), std::string::npos) << error;
  }
  OdometryTable table;
  std::string error;
  EXPECT_FALSE(table.load("/nonexistent/odometry.csv", error));
  EXPECT_NE(error.find("cannot open '/nonexistent/odometry.csv'"), std::string::npos) << error;
  EXPECT_FALSE(table.at(0.0).has_value());
}

TEST(Positions, SkipsOneHeaderLineAndReadsTheFirstFourColumns) {
  const TempCsv csv("t,track_id,x,y,vx,vy,heading\n0.1,7,1.5,-0.5,0,0,0\n0.2,8.0,2,3\n");
  std::vector<PositionRow> rows;
  std::string error;
  ASSERT_TRUE(load_positions(csv.path(), rows, error)) << error;
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_DOUBLE_EQ(rows[0].t, 0.1);
  EXPECT_EQ(rows[0].id, 7);
  EXPECT_DOUBLE_EQ(rows[0].x, 1.5);
  EXPECT_DOUBLE_EQ(rows[0].y, -0.5);
  EXPECT_EQ(rows[1].id, 8);
}

TEST(Positions, RefusesAHeaderAfterTheFirstLineAndShortRows) {
  for (const char* text : {"0,1,2,3\nt,id,x,y\n", "0,1,2\n"}) {
    const TempCsv csv(text);
    std::vector<PositionRow> rows;
    std::string error;
    EXPECT_FALSE(load_positions(csv.path(), rows, error)) << text;
    EXPECT_NE(error.find("expected t,id,x,y"), std::string::npos) << error;
  }
}

TEST(Positions, RefusesTheSameIdTwiceInOneScan) {
  const TempCsv csv("0.1,3,1,1\n0.1,4,2,2\n0.2,3,1,1\n0.1,3,1.5,1\n");
  std::vector<PositionRow> rows;
  std::string error;
  EXPECT_FALSE(load_positions(csv.path(), rows, error));
  EXPECT_NE(error.find(csv.path() + ": line 4: id 3 at t 0.1 again (first on line 1)"), std::string::npos)
      << error;
}

// A scan line: t, 2 unused fields, angle_min, increment, range_min, range_max, beam count, ranges.
std::string scan_line(const std::string& geometry) {
  return "1.0,0,0," + geometry + ",1,1,1\n";
}

TEST(RecordingReader, RefusesNonsenseGeometryNamingTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"0,1e308,0.02,5.6,3", "angle increment 1e308"},
      {"0,-0.01,0.02,5.6,3", "angle increment -0.01"},
      {"0,nan,0.02,5.6,3", "angle increment nan"},
      {"0,4,0.02,5.6,3", "angle increment 4 is not positive with the 3 beams spanning at most one turn"},
      {"inf,0.01,0.02,5.6,3", "angle_min inf"},
      {"0,0.01,5.6,0.02,3", "range_min 5.6 and range_max 0.02"},
      {"0,0.01,-1,5.6,3", "range_min -1"},
      {"0,0.01,0.02,inf,3", "range_min 0.02 and range_max inf"},
      {"0,0.01,0.02,1e9,3", "range_min 0.02 and range_max 1e9"},
  };
  for (const auto& [geometry, fragment] : cases) {
    const TempCsv csv(scan_line(geometry));
    RecordingReader reader;
    std::string error;
    ASSERT_TRUE(reader.open(csv.path(), error)) << error;
    RecordedScan scan;
    EXPECT_FALSE(reader.next(scan, error)) << geometry;
    EXPECT_FALSE(reader.read_failed());
    EXPECT_NE(error.find("line 1: " + fragment), std::string::npos) << geometry << ": " << error;
  }
  // A URG-04LX's geometry is read.
  const TempCsv good(scan_line("-2.0862,0.0061359,0.02,5.6,3"));
  RecordingReader reader;
  std::string error;
  ASSERT_TRUE(reader.open(good.path(), error)) << error;
  RecordedScan scan;
  EXPECT_TRUE(reader.next(scan, error)) << error;
  EXPECT_EQ(scan.scan.count, 3);
}

}  // namespace

// Found by the recordings fuzz target: a scan line whose geometry or ranges are out of limits was read as a
// scan (a range of 1e100 became inf in the float array, an infinite wheel counter a NaN pose).
TEST(RecordingReader, RefusesScansOutsideTheGeometryLimits) {
  struct Case {
    std::string line;
    const char* fragment;
  };
  const std::vector<Case> cases = {
      {"1.0,1.0,laser,-1.5,0.5,0.02,10.0,3,1.0,1e100,2.0", "line 1: bad range '1e100' at beam 1"},
      {"1.0,1.0,laser,nan,0.5,0.02,10.0,3,1.0,1.5,2.0", "line 1: angle_min nan is not a finite angle"},
      {"1.0,1.0,laser,-1.5,inf,0.02,10.0,3,1.0,1.5,2.0", "line 1: angle increment inf is not positive"},
      {"1.0,1.0,laser,-1.5,0.5,5.0,1.0,3,1.0,1.5,2.0", "line 1: range_min 5.0 and range_max 1.0 are not"},
      {"1.0,1.0,laser,-1.5,0.5,0.02,inf,3,1.0,1.5,2.0", "line 1: range_min 0.02 and range_max inf are not"},
      {"1e300,1.0,laser,-1.5,0.5,0.02,10.0,3,1.0,1.5,2.0", "line 1: bad t"},
  };
  for (const Case& c : cases) {
    const TempCsv csv(c.line + "\n");
    RecordingReader reader;
    std::string error;
    ASSERT_TRUE(reader.open(csv.path(), error)) << error;
    RecordedScan scan;
    EXPECT_FALSE(reader.next(scan, error)) << c.line;
    EXPECT_NE(error.find(c.fragment), std::string::npos) << error;
  }
  // Inf, nan, 0 and negative ranges are "no return"; the line is read.
  const TempCsv good("1.0,1.0,laser,-1.5,0.5,0.02,10.0,4,inf,nan,-1.0,2.5\n");
  RecordingReader reader;
  std::string error;
  ASSERT_TRUE(reader.open(good.path(), error)) << error;
  RecordedScan scan;
  ASSERT_TRUE(reader.next(scan, error)) << error;
  EXPECT_EQ(scan.scan.count, 4);
  EXPECT_EQ(scan.scan.ranges[0], 0.0F);
  EXPECT_EQ(scan.scan.ranges[1], 0.0F);
  EXPECT_EQ(scan.scan.ranges[2], 0.0F);
  EXPECT_FLOAT_EQ(scan.scan.ranges[3], 2.5F);
}

TEST(RecordingReader, RefusesBreezySlamLinesWithNonFiniteTimesCountersOrRanges) {
  // 25 header fields (time, then the wheel counters as fields 3 and 4) and 682 ranges in mm.
  const auto line = [](const std::string& t, const std::string& left, const std::string& range) {
    std::string l = t + " 0 " + left + " 100";
    for (int i = 4; i < 25; ++i) {
      l += " 0";
    }
    for (int i = 0; i < 682; ++i) {
      l += i == 7 ? " " + range : " 1000";
    }
    return l + "\n";
  };
  const std::string path = "/tmp/robogame-table-" + std::to_string(getpid()) + ".dat";
  struct Case {
    std::string text;
    const char* fragment;
  };
  const std::vector<Case> cases = {
      {line("1000", "100", "1000") + line("inf", "100", "1000"), "line 2: bad timestamp or wheel ticks"},
      {line("1000", "100", "1000") + line("2000", "-inf", "1000"), "line 2: bad timestamp or wheel ticks"},
      {line("1000", "100", "1e100"), "line 1: bad range '1e100' at beam 7"},
      {line("1000", "100", "nan"), "line 1: bad range 'nan' at beam 7"},
  };
  for (const Case& c : cases) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    ASSERT_EQ(std::fwrite(c.text.data(), 1, c.text.size(), f), c.text.size());
    std::fclose(f);
    RecordingReader reader;
    std::string error;
    ASSERT_TRUE(reader.open(path, error)) << error;
    RecordedScan scan;
    std::string last_error;
    while (reader.next(scan, error) || !error.empty()) {
      if (!error.empty()) {
        last_error = error;
        break;
      }
      EXPECT_TRUE(std::isfinite(scan.odometry.position.x) && std::isfinite(scan.odometry.heading));
    }
    EXPECT_NE(last_error.find(c.fragment), std::string::npos) << last_error;
  }
  std::remove(path.c_str());
}

}  // namespace robogame::recordings

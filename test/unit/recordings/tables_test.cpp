// The small CSV tables that go with a laser recording: odometry (t,x,y,heading) and positions (t,id,x,y,...).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>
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

}  // namespace
}  // namespace robogame::recordings

// The tracker on real recordings (test/data/laser/README.md) and the CLEAR MOT scorer.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "app/leg_model/leg_model_file.hpp"
#include "app/recordings/clear_mot.hpp"
#include "app/recordings/recordings.hpp"
#include "firmware/perception/tracker.hpp"

namespace robogame::recordings {
namespace {

std::string data_file(const std::string& name) {
  return std::string(ROBOGAME_LASER_DATA_DIR) + "/" + name;
}

// Fails (does not skip) when a recording is missing: these numbers are part of the acceptance.
void require_file(const std::string& path) {
  ASSERT_TRUE(std::filesystem::exists(path))
      << "real laser recording missing: " << path << " (it is part of the repository: test/data/laser)";
}

struct RunResult {
  std::size_t scans = 0;
  std::size_t scans_with_people = 0;
  std::vector<double> scan_times;
  std::vector<PositionRow> tracks;  // laser frame
};

// `leg_model` nullptr: the hand-written leg tests and the travel rule ([perception] leg_model = "none");
// otherwise that classifier with the defaults (evidence confirms too), as the service and the simulator run.
void run_recording(const std::string& path, RunResult& out, const perception::LegModel* leg_model = nullptr) {
  RecordingReader reader;
  std::string error;
  ASSERT_TRUE(reader.open(path, error)) << error;
  perception::Params params;
  params.leg_model = leg_model;
  auto tracker = std::make_unique<perception::PersonTracker>(params);
  auto scan = std::make_unique<RecordedScan>();
  while (reader.next(*scan, error)) {
    ASSERT_EQ(tracker->process(scan->scan, scan->has_odometry ? scan->odometry : core::Pose2{}),
              perception::ScanStatus::kOk);
    ++out.scans;
    out.scan_times.push_back(scan->t);
    out.scans_with_people += tracker->people().empty() ? 0 : 1;
    for (const perception::PersonEstimate& p : tracker->people()) {
      const core::Vec2 local = tracker->laser_pose().inverse_transform(p.position);
      out.tracks.push_back({scan->t, static_cast<long>(p.track_id), local.x, local.y});
    }
  }
  ASSERT_TRUE(error.empty()) << error;
}

double share_with_people(const RunResult& r) {
  return static_cast<double>(r.scans_with_people) / static_cast<double>(r.scans);
}

// With the shipped classifier (which was trained on these recordings too: an in-sample check, the held-out
// numbers are in docs/perception.md) the people-free recordings keep few people; the aim of under
// 1 % is not met: these bounds guard what the defaults measure today (breezyslam_exp1 4.1 %, whose
// remaining tracks are leg pairs beside the robot between 240 s and 256 s; legs_negative_2 left, rear and
// right 0 %, 3.0 % and 0 %; without the rigid-pair evidence breezyslam_exp1 9.0 % and rear 8.0 %).
TEST(RealRecordings, PeopleFreeRecordingsWithTheShippedClassifier) {
  struct Case {
    const char* file;
    std::size_t scans;
    double max_share;
  };
  const Case cases[] = {{"breezyslam_exp1.dat.gz", 756U, 0.06},
                        {"legs/legs_negative_2_left_scan_scans.csv.gz", 435U, 0.02},
                        {"legs/legs_negative_2_rear_scan_scans.csv.gz", 435U, 0.05},
                        {"legs/legs_negative_2_right_scan_scans.csv.gz", 434U, 0.03}};
  for (const Case& c : cases) {
    const std::string path = data_file(c.file);
    require_file(path);
    RunResult r;
    run_recording(path, r, &leg_model::builtin_leg_model());
    EXPECT_EQ(r.scans, c.scans) << c.file;
    std::printf("%s, shipped classifier: %zu of %zu scans report a person (%.2f %%)\n", c.file,
                r.scans_with_people, r.scans, 100.0 * share_with_people(r));
    EXPECT_LT(share_with_people(r), c.max_share) << c.file;
  }
}

// Without the classifier (hand-written leg tests, travel rule): the corridor stays free of people.
TEST(RealRecordings, BreezySlamCorridorHasFewerThanOnePercentScansWithAPerson) {
  const std::string path = data_file("breezyslam_exp1.dat.gz");
  require_file(path);
  RunResult r;
  run_recording(path, r);
  EXPECT_EQ(r.scans, 756U);
  const double rate = static_cast<double>(r.scans_with_people) / static_cast<double>(r.scans);
  std::printf("breezyslam_exp1: %zu of %zu scans report a person (%.2f %%)\n", r.scans_with_people, r.scans,
              100.0 * rate);
  EXPECT_LT(rate, 0.01);
}

// The shipped classifier with evidence: fewer false positives than the travel rule (104), at most the
// issue's 50; the matches stay above the travel rule's floor. (In-sample: the classifier saw this recording;
// trained without it the tracker matches 27 labels with 46 false positives, docs/perception.md.) MOTP is
// 0.099 m on x86-64 and 0.101 m on aarch64 (libm's last bits move a few features across a tree's
// threshold), so its bound is 0.11 m rather than the 0.10 m aim.
TEST(RealRecordings, ClearMotOnGeneralTrackingMoving1WithTheShippedClassifier) {
  const std::string scans = data_file("general_tracking_moving_1_scans.csv.gz");
  const std::string truth = data_file("general_tracking_moving_1_gt.csv");
  require_file(scans);
  require_file(truth);
  RunResult r;
  run_recording(scans, r, &leg_model::builtin_leg_model());
  std::vector<PositionRow> labels;
  std::string error;
  ASSERT_TRUE(load_positions(truth, labels, error)) << error;
  const ClearMotResult m = score_clear_mot(r.scan_times, r.tracks, labels, 0.75);
  std::printf(
      "general_tracking_moving_1, shipped classifier: matches %zu misses %zu fp %zu idsw %zu motp %.3f mota "
      "%.3f\n",
      m.matches, m.misses, m.false_positives, m.id_switches, m.motp, m.mota);
  EXPECT_GE(m.matches, 40U);
  EXPECT_LE(m.false_positives, 50U);
  EXPECT_LE(m.id_switches, 2U);
  EXPECT_LT(m.motp, 0.11);
}

TEST(RealRecordings, ClearMotOnGeneralTrackingMoving1) {
  const std::string scans = data_file("general_tracking_moving_1_scans.csv.gz");
  const std::string truth = data_file("general_tracking_moving_1_gt.csv");
  require_file(scans);
  require_file(truth);
  RunResult r;
  run_recording(scans, r);
  EXPECT_EQ(r.scans, 873U);
  std::vector<PositionRow> labels;
  std::string error;
  ASSERT_TRUE(load_positions(truth, labels, error)) << error;
  ASSERT_EQ(labels.size(), 153U);
  const ClearMotResult m = score_clear_mot(r.scan_times, r.tracks, labels, 0.75);
  std::printf("general_tracking_moving_1: matches %zu misses %zu fp %zu idsw %zu motp %.3f mota %.3f\n",
              m.matches, m.misses, m.false_positives, m.id_switches, m.motp, m.mota);
  EXPECT_EQ(m.matches + m.misses, m.labels);
  // Floors from what the tracker achieves today (docs/perception.md): a regression guard, not a goal.
  // 48 matches, MOTP 0.119 m: the third person matched (label 1000) is seen by one leg in most scans and
  // is followed 0.16 m off on average; the two people matched before (1005, 1006) keep the earlier bound.
  EXPECT_GE(m.matches, 40U);
  EXPECT_LE(m.id_switches, 2U);
  EXPECT_LT(m.motp, 0.14);
  std::vector<PositionRow> earlier;
  std::copy_if(labels.begin(), labels.end(), std::back_inserter(earlier),
               [](const PositionRow& l) { return l.id == 1005 || l.id == 1006; });
  const ClearMotResult e = score_clear_mot(r.scan_times, r.tracks, earlier, 0.75);
  std::printf("  labels 1005 and 1006: matches %zu of %zu, motp %.3f\n", e.matches, e.labels, e.motp);
  EXPECT_GE(e.matches, 25U);
  EXPECT_LT(e.motp, 0.12);
}

TEST(ClearMot, CountsMatchesMissesFalsePositivesAndSwitches) {
  const std::vector<double> scan_times{0.0, 1.0, 2.0, 3.0};
  // Label 1 walks along x; labels arrive 50 ms after their scan.
  const std::vector<PositionRow> labels{
      {0.05, 1, 0.0, 0.0}, {1.05, 1, 0.1, 0.0}, {2.05, 1, 0.2, 0.0}, {3.05, 1, 0.3, 0.0}};
  const std::vector<PositionRow> tracks{
      {0.0, 7, 0.05, 0.0},  // match
      {1.0, 7, 0.15, 0.0},  // match
      {1.0, 9, 3.0, 3.0},   // false positive
      // scan 2: nothing -> miss
      {3.0, 8, 0.3, 0.1},  // match by another track: identity switch
  };
  const ClearMotResult m = score_clear_mot(scan_times, tracks, labels, 0.75);
  EXPECT_EQ(m.frames, 4U);
  EXPECT_EQ(m.matches, 3U);
  EXPECT_EQ(m.misses, 1U);
  EXPECT_EQ(m.false_positives, 1U);
  EXPECT_EQ(m.id_switches, 1U);
  EXPECT_NEAR(m.motp, (0.05 + 0.05 + 0.1) / 3.0, 1e-9);
  EXPECT_NEAR(m.mota, 1.0 - 3.0 / 4.0, 1e-9);
}

TEST(Recordings, ATruncatedRecordingIsAnErrorNamingTheFile) {
  const std::string whole = data_file("general_tracking_moving_1_scans.csv.gz");
  require_file(whole);
  const std::string cut = testing::TempDir() + "general_tracking_moving_1_cut.csv.gz";
  std::filesystem::copy_file(whole, cut, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(cut, std::filesystem::file_size(whole) / 2);
  RecordingReader reader;
  std::string error;
  ASSERT_TRUE(reader.open(cut, error)) << error;
  auto scan = std::make_unique<RecordedScan>();
  std::size_t scans = 0;
  while (reader.next(*scan, error)) {
    ++scans;
  }
  std::filesystem::remove(cut);
  EXPECT_GT(scans, 0U);
  EXPECT_LT(scans, 873U);
  EXPECT_TRUE(reader.read_failed());
  EXPECT_NE(error.find(cut), std::string::npos) << error;
  EXPECT_NE(error.find("truncated or corrupt gzip data"), std::string::npos) << error;
  EXPECT_FALSE(reader.next(*scan, error));
  EXPECT_TRUE(error.empty()) << error;
}

TEST(ClearMot, SettledCountsLeaveOutEachPersonsFirstSeconds) {
  const std::vector<double> scan_times{0.0, 0.5, 1.0, 1.5, 2.0, 2.5};
  // Person 1 is labelled from 0.0 s and tracked from 0.5 s, person 2 labelled from 1.0 s and tracked from
  // 2.0 s.
  std::vector<PositionRow> labels;
  std::vector<PositionRow> tracks;
  for (const double t : scan_times) {
    labels.push_back({t, 1, 1.0, 0.0});
    if (t >= 0.5) {
      tracks.push_back({t, 7, 1.0, 0.05});
    }
    if (t >= 1.0) {
      labels.push_back({t, 2, 3.0, 0.0});
    }
    if (t >= 2.0) {
      tracks.push_back({t, 8, 3.0, 0.05});
    }
  }
  const ClearMotResult all = score_clear_mot(scan_times, tracks, labels, 0.75);
  EXPECT_EQ(all.labels, 10U);
  EXPECT_EQ(all.matches, 7U);
  EXPECT_EQ(all.settled_labels, 10U);
  EXPECT_EQ(all.settled_matches, 7U);
  const ClearMotResult settled = score_clear_mot(scan_times, tracks, labels, 0.75, 1.0);
  EXPECT_EQ(settled.labels, all.labels);  // the scores themselves are the same
  EXPECT_EQ(settled.matches, all.matches);
  EXPECT_EQ(settled.false_positives, all.false_positives);
  EXPECT_EQ(settled.settled_labels, 4U + 2U);  // person 1 from 1.0 s, person 2 from 2.0 s
  EXPECT_EQ(settled.settled_matches, 6U);      // not person 1's match at 0.5 s
}

// Labels the scan does not show (fewer than min_returns returns on the person's legs) are left out of the
// seen share only; labels without a count are taken as shown.
TEST(ClearMot, TheSeenShareLeavesOutLabelsWithoutReturns) {
  const std::vector<double> scan_times{0.0, 0.1, 0.2, 0.3};
  std::vector<PositionRow> labels;
  std::vector<PositionRow> tracks;
  for (const double t : scan_times) {
    const bool hidden = t > 0.15;  // person 1 walks behind something at 0.2 s and is not tracked there
    labels.push_back({t, 1, 1.0, 0.0, hidden ? 0 : 12});
    labels.push_back({t, 2, 3.0, 0.0, t < 0.05 ? 2 : -1});
    if (!hidden) {
      tracks.push_back({t, 7, 1.0, 0.05});
    }
    tracks.push_back({t, 8, 3.0, 0.05});
  }
  const ClearMotResult r = score_clear_mot(scan_times, tracks, labels, 0.75, 0.0, 3);
  EXPECT_EQ(r.labels, 8U);
  EXPECT_EQ(r.matches, 6U);
  EXPECT_EQ(r.misses, 2U);  // the scores count every label
  EXPECT_EQ(r.settled_labels, 8U);
  EXPECT_EQ(r.settled_matches, 6U);
  EXPECT_EQ(r.seen_settled_labels, 5U);  // not person 1 hidden (0 returns) nor person 2 with 2 returns
  EXPECT_EQ(r.seen_settled_matches, 5U);
  const ClearMotResult any = score_clear_mot(scan_times, tracks, labels, 0.75, 0.0, 1);
  EXPECT_EQ(any.seen_settled_labels, 6U);
}

TEST(Recordings, LabelsReadTheirReturnsFromAFifthColumn) {
  const std::string path = testing::TempDir() + "labels_with_returns.csv";
  {
    std::ofstream out(path);
    out << "# t,id,x,y,returns\n0.0,1,1.0,2.0,7\n0.0,2,3.0,4.0\n0.1,1,1.0,2.0,1.5\n";
  }
  std::vector<PositionRow> rows;
  std::string error;
  EXPECT_FALSE(load_labels(path, rows, error));
  EXPECT_NE(error.find("line 4:"), std::string::npos) << error;
  EXPECT_NE(error.find("'1.5' is not a whole number >= 0"), std::string::npos) << error;
  {
    std::ofstream out(path);
    out << "0.0,1,1.0,2.0,7\n0.0,2,3.0,4.0\n";
  }
  ASSERT_TRUE(load_labels(path, rows, error)) << error;
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_EQ(rows[0].returns, 7);
  EXPECT_EQ(rows[1].returns, -1);
  ASSERT_TRUE(load_positions(path, rows, error)) << error;
  EXPECT_EQ(rows[0].returns, -1);  // a tracks file's fifth column is a velocity, not a count
}

TEST(Recordings, ReportsABadLineAndReadsOn) {
  const std::string path = testing::TempDir() + "bad_scans.csv";
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fprintf(
      f, "# header\n1.0,1.0,laser,-1.0,0.5,0.02,5.6,3,1.0,inf,nan\n2.0,2.0,laser,-1.0,0.5,0.02,5.6,3,1.0\n");
  std::fclose(f);
  RecordingReader reader;
  std::string error;
  ASSERT_TRUE(reader.open(path, error));
  RecordedScan scan;
  ASSERT_TRUE(reader.next(scan, error)) << error;
  EXPECT_EQ(scan.t_text, "1.0");
  EXPECT_EQ(scan.scan.count, 3U);
  EXPECT_FLOAT_EQ(scan.scan.ranges[0], 1.0F);
  EXPECT_FLOAT_EQ(scan.scan.ranges[1], 0.0F);  // inf = no return
  EXPECT_FALSE(reader.next(scan, error));
  EXPECT_NE(error.find("line 3"), std::string::npos) << error;
  EXPECT_FALSE(reader.next(scan, error));
  EXPECT_TRUE(error.empty());
}

}  // namespace
}  // namespace robogame::recordings

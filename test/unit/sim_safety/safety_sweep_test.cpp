// The safety sweep: a reduced run counts the same on one and two threads, every injected outage is one
// stale stop, the limits hold; the built-in scenes are the files.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/robogame-sim/safety/safety_sweep.hpp"
#include "app/robogame-sim/safety/scenes.hpp"
#include "app/robogame-sim/sim/scene.hpp"

namespace robogame::sim {
namespace {

void expect_same_scene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_DOUBLE_EQ(a.width_m, b.width_m);
  EXPECT_DOUBLE_EQ(a.depth_m, b.depth_m);
  ASSERT_EQ(a.segments.size(), b.segments.size());
  ASSERT_EQ(a.circles.size(), b.circles.size());
  for (std::size_t i = 0; i < a.circles.size(); ++i) {
    EXPECT_DOUBLE_EQ(a.circles[i].centre.x, b.circles[i].centre.x);
    EXPECT_DOUBLE_EQ(a.circles[i].centre.y, b.circles[i].centre.y);
    EXPECT_DOUBLE_EQ(a.circles[i].radius, b.circles[i].radius);
  }
}

TEST(SafetyScenes, BuiltInScenesAreTheFilesAndValid) {
  for (const std::string name : {"lounge", "corridor"}) {
    const SceneLoadResult file =
        load_scene_file(std::string(ROBOGAME_SOURCE_DIR) + "/config/scenes/" + name + ".toml");
    ASSERT_TRUE(file.ok()) << file.errors.front();
    const std::optional<Scene> builtin = builtin_scene(name);
    ASSERT_TRUE(builtin.has_value()) << name;
    expect_same_scene(*builtin, file.scene);
  }
  // The lounge has its furniture: a sofa and two armchairs (4 sides each), 24 table and chair legs and a
  // pedestal.
  const std::optional<Scene> lounge = builtin_scene("lounge");
  ASSERT_TRUE(lounge.has_value());
  EXPECT_EQ(lounge->segments.size(), 4U + 3U * 4U);
  EXPECT_EQ(lounge->circles.size(), 4U + 5U * 4U + 1U);
  EXPECT_FALSE(builtin_scene("garden").has_value());
  const std::vector<Scene> scenes = safety_scenes();
  ASSERT_EQ(scenes.size(), 3U);
  EXPECT_EQ(scenes[0].name, "lab");
}

TEST(SafetySweep, AReducedRunCountsTheSameOnOneAndTwoThreads) {
  const std::vector<Scene> scenes = safety_scenes();
  // One game in the lounge with one bystander, one in the corridor with two, device outages on.
  std::vector<SafetySessionPlan> plans(2);
  plans[0].scene = 1;
  plans[0].preset = PlayerPreset::kSkilled;
  plans[0].games = 1;
  plans[0].bystanders = 1;
  plans[0].seed = 11;
  plans[1] = plans[0];
  plans[1].scene = 2;
  plans[1].bystanders = 2;
  plans[1].seed = 12;
  std::vector<std::string> one_notes;
  std::vector<std::string> two_notes;
  const SafetyCounts one = run_safety_sweep(scenes, plans, {}, SafetyTolerances{}, 1, &one_notes);
  const SafetyCounts two = run_safety_sweep(scenes, plans, {}, SafetyTolerances{}, 2, &two_notes);
  EXPECT_EQ(safety_summary_line(one), safety_summary_line(two));
  EXPECT_EQ(one.ticks, two.ticks);
  EXPECT_EQ(one.emergency_brakes, two.emergency_brakes);
  EXPECT_EQ(one_notes, two_notes);
  EXPECT_EQ(one.sessions, 2);
  EXPECT_EQ(one.cut_short, 0);
  EXPECT_EQ(one.games, 2);
  EXPECT_EQ(one.limit_violations, 0U);
  // Every contact tick is put down to who closed the gap, the robot or the person, once.
  EXPECT_EQ(one.contacts, one.contacts_robot_closing + one.contacts_person_closing);
  EXPECT_EQ(one.contacts_robot_closing, two.contacts_robot_closing);
  EXPECT_LE(one.abandoned_stuck, one.abandoned);
  EXPECT_EQ(one.escapes, two.escapes);
  // Every outage outlasts its device's timeout: each is one stop on stale input, and nothing else is.
  EXPECT_GT(one.outages, 0U);
  EXPECT_EQ(one.stale_stops, one.outages);
  for (const std::string& n : one_notes) {
    std::printf("  %s\n", n.c_str());
  }
  std::printf("%s\n", safety_summary_line(one).c_str());
  const std::string line = safety_summary_line(one);
  EXPECT_EQ(line.rfind("safety: games=2 contacts=", 0), 0U) << line;
  EXPECT_NE(line.find(" separation_violations="), std::string::npos);
  EXPECT_NE(line.find(" limit_violations=0 stale_stops="), std::string::npos);
  EXPECT_NE(line.find(" abandoned="), std::string::npos);
}

TEST(SafetySweep, PlansCoverScenesPresetsAndBystanders) {
  const std::vector<SafetySessionPlan> plans = plan_safety_sweep(1000, 1, 3);
  int games = 0;
  std::vector<int> per_scene(3, 0);
  int two_bystanders = 0;
  for (const SafetySessionPlan& p : plans) {
    games += p.games;
    per_scene.at(p.scene) += p.games;
    two_bystanders += p.bystanders == 2 ? 1 : 0;
    EXPECT_NE(p.preset, PlayerPreset::kWaiting);
  }
  EXPECT_EQ(games, 1000);
  for (const int g : per_scene) {
    EXPECT_GT(g, 300);
  }
  EXPECT_EQ(two_bystanders, static_cast<int>(plans.size() / 2));
}

}  // namespace
}  // namespace robogame::sim

// The tracker on simulated URG-04LX scans with exact truth.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "app/leg_model/leg_model_file.hpp"
#include "app/robogame-sim/world/gait.hpp"
#include "app/robogame-sim/world/laser_model.hpp"
#include "app/robogame-sim/world/scene.hpp"
#include "firmware/perception/tracker.hpp"
#include "test/support/alloc_counter.hpp"

namespace robogame::perception {
namespace {

constexpr double kScanPeriod = 0.1;

// A room 10 m x 8 m around the laser, so that every beam has a background.
void add_room(sim::Scene& scene) {
  scene.segments.push_back({{-2.0, -4.0}, {8.0, -4.0}});
  scene.segments.push_back({{8.0, -4.0}, {8.0, 4.0}});
  scene.segments.push_back({{8.0, 4.0}, {-2.0, 4.0}});
  scene.segments.push_back({{-2.0, 4.0}, {-2.0, -4.0}});
}

// Chairs and a table (thin legs in squares), a wall corner and a door frame.
void add_clutter(sim::Scene& scene) {
  for (const core::Vec2 c : {core::Vec2{2.0, 2.0}, core::Vec2{3.5, -1.5}}) {
    for (const core::Vec2 o :
         {core::Vec2{0.2, 0.2}, core::Vec2{-0.2, 0.2}, core::Vec2{0.2, -0.2}, core::Vec2{-0.2, -0.2}}) {
      scene.circles.push_back({c + o, 0.02});
    }
  }
  for (const core::Vec2 o :
       {core::Vec2{0.0, 0.0}, core::Vec2{0.8, 0.0}, core::Vec2{0.0, 0.6}, core::Vec2{0.8, 0.6}}) {
    scene.circles.push_back({core::Vec2{1.5, -2.8} + o, 0.03});  // table legs
  }
  scene.segments.push_back({{5.0, 1.0}, {5.0, 2.5}});  // a wall corner
  scene.segments.push_back({{5.0, 1.0}, {6.5, 1.0}});
  scene.segments.push_back({{4.0, -3.0}, {4.0, -2.9}});  // door frame jambs
  scene.segments.push_back({{4.0, -2.9}, {4.1, -2.9}});
}

struct Walker {
  std::function<core::Vec2(double)> path;  // position at time t (world frame)
  sim::WalkingPerson body;  // the simulated world's gait: 0.18 m of swing per m/s, up to 0.22 m
};

struct ScanResult {
  double t = 0.0;
  std::vector<core::Vec2> truth;  // one per walker, world frame
  std::vector<double> truth_heading;
  std::vector<PersonEstimate> people;  // tracker output, odometry frame = world frame here
};

// Runs `walkers` for `duration` seconds past static `extra` objects, seen from a laser at `laser_at(t)`.
std::vector<ScanResult> run(
    std::vector<Walker>& walkers, double duration, PersonTracker& tracker,
    const std::function<void(sim::Scene&)>& extra,
    const std::function<core::Pose2(double)>& laser_at = [](double) { return core::Pose2{}; },
    double noise = 0.01) {
  sim::LaserParams laser;
  laser.sigma_near = noise;  // the same sigma at every range
  laser.sigma_relative = 0.0;
  laser.dropout = 0.01;
  sim::LaserModel caster(laser, 42);
  auto scan = std::make_unique<core::LaserScan>();
  std::vector<ScanResult> results;
  for (double t = 0.0; t < duration; t += kScanPeriod) {
    sim::Scene scene;
    add_room(scene);
    extra(scene);
    ScanResult r;
    r.t = t;
    for (Walker& w : walkers) {
      const core::Vec2 p = w.path(t);
      const core::Vec2 ahead = w.path(t + 0.05) - w.path(t - 0.05);
      w.body.set_state(p, ahead.angle(), ahead.norm() / 0.1);
      w.body.add_to(scene);
      r.truth.push_back(p);
      r.truth_heading.push_back(ahead.angle());
    }
    const core::Pose2 laser_pose = laser_at(t);
    caster.scan_from(laser_pose, scene.segments, scene.circles,
                     core::time_from_ns(static_cast<std::int64_t>(1e9 + t * 1e9)), *scan);
    EXPECT_EQ(tracker.process(*scan, laser_pose), ScanStatus::kOk);
    r.people.assign(tracker.people().begin(), tracker.people().end());
    results.push_back(std::move(r));
  }
  return results;
}

// The track nearest to `p` within `gate`, or nullptr.
const PersonEstimate* nearest(const std::vector<PersonEstimate>& people, core::Vec2 p, double gate) {
  const PersonEstimate* best = nullptr;
  for (const PersonEstimate& e : people) {
    const double d = core::distance(e.position, p);
    if (d < gate && (best == nullptr || d < core::distance(best->position, p))) {
      best = &e;
    }
  }
  return best;
}

// A straight walk from a to b at `speed`, then standing at b.
std::function<core::Vec2(double)> line_walk(core::Vec2 a, core::Vec2 b, double speed, double start = 0.0) {
  return [=](double t) {
    const double len = core::distance(a, b);
    const double s = std::clamp((t - start) * speed, 0.0, len);
    return a + (b - a) * (s / len);
  };
}

TEST(TrackerSim, TracksOnePersonWalkingAcross) {
  auto tracker = std::make_unique<PersonTracker>();
  std::vector<Walker> walkers(1);
  walkers[0].path = line_walk({2.5, -2.5}, {2.5, 2.5}, 1.0);
  const auto results = run(walkers, 5.0, *tracker, [](sim::Scene&) {});
  int matched = 0;
  std::uint32_t id = 0;
  for (const ScanResult& r : results) {
    // Walking across the beams one leg often hides the other, so the birth from a pair of legs waits for
    // the swing to part them: confirmed at 1.8 s.
    if (r.t < 2.0 || r.t > 4.5) {
      continue;
    }
    const PersonEstimate* e = nearest(r.people, r.truth[0], 0.3);
    ASSERT_NE(e, nullptr) << "lost at t=" << r.t;
    if (id == 0) {
      id = e->track_id;
    }
    EXPECT_EQ(e->track_id, id);
    EXPECT_NEAR(e->velocity.y, 1.0, 0.35);
    EXPECT_TRUE(e->heading_from_motion);
    EXPECT_NEAR(core::angle_difference(e->heading, core::kPi / 2), 0.0, 0.35);
    EXPECT_GT(e->position_variance_xx, 0.0);
    ++matched;
  }
  EXPECT_GT(matched, 25);
}

TEST(TrackerSim, HoldsHeadingWhileThePersonStandsAndKeepsTheTrack) {
  auto tracker = std::make_unique<PersonTracker>();
  std::vector<Walker> walkers(1);
  walkers[0].path = line_walk({2.0, -1.5}, {2.0, 0.5}, 1.0);  // walks 2 s north, then stands 4 s
  const auto results = run(walkers, 6.0, *tracker, [](sim::Scene&) {});
  const ScanResult& last = results.back();
  const PersonEstimate* e = nearest(last.people, last.truth[0], 0.3);
  ASSERT_NE(e, nullptr) << "a confirmed person standing still must stay tracked";
  EXPECT_FALSE(e->heading_from_motion);
  EXPECT_NEAR(core::angle_difference(e->heading, core::kPi / 2), 0.0, 0.4);
  EXPECT_LT(e->velocity.norm(), 0.15);
}

// Someone other than the player who stands long (watching the game) stays tracked: their returns are kept
// out of the static model like the player's, and once learnt static they still feed their own track.
TEST(TrackerSim, ABystanderStandingLongStaysTracked) {
  auto tracker = std::make_unique<PersonTracker>();
  std::vector<Walker> walkers(2);
  walkers[0].path = line_walk({1.8, -1.8}, {1.8, 0.0}, 0.8);  // the player walks up and stands
  walkers[1].path = line_walk({4.0, -2.0}, {4.0, 0.5}, 1.0);  // a bystander 4 m away walks, then stands 12 s
  const auto results = run(walkers, 14.5, *tracker, [](sim::Scene&) {});
  const ScanResult& last = results.back();
  ASSERT_NE(tracker->player(), nullptr);
  EXPECT_LT(core::distance(tracker->player()->position, last.truth[0]), 0.3);
  const PersonEstimate* bystander = nearest(last.people, last.truth[1], 0.3);
  ASSERT_NE(bystander, nullptr) << "a confirmed person standing for 12 s must stay tracked";
  EXPECT_FALSE(bystander->is_player);
}

// The time (s) from which `walker` is tracked in every scan to the end of the run, or -1 if never.
double tracked_from(const std::vector<ScanResult>& results, std::size_t walker) {
  double from = -1.0;
  for (const ScanResult& r : results) {
    const bool seen = nearest(r.people, r.truth[walker], 0.3) != nullptr;
    if (!seen) {
      from = -1.0;
    } else if (from < 0.0) {
      from = r.t;
    }
  }
  return from;
}

// tracked_from for one walker on `path` in the empty room, tracked with `params`.
double walker_tracked_from(const Params& params, std::function<core::Vec2(double)> path, double duration) {
  auto tracker = std::make_unique<PersonTracker>(params);
  std::vector<Walker> walkers(1);
  walkers[0].path = std::move(path);
  return tracked_from(run(walkers, duration, *tracker, [](sim::Scene&) {}), 0);
}

// Someone who first mills about on the spot (a track is born on their legs and gathers a crooked path)
// is confirmed soon after they walk off: confirmation looks at the latest scans, not at the whole path
// since the track's birth, which stays crooked until the track is dropped for its age and born again.
TEST(TrackerSim, APersonWhoMilledAboutIsConfirmedSoonAfterWalkingOff) {
  const auto milling_then_walking = [](double t) {
    const core::Vec2 centre{2.5, -1.5};
    if (t < 3.0) {  // a circle of 0.3 m radius at 0.6 m/s
      const double a = 2.0 * t;
      return centre + core::Vec2{0.3 * std::cos(a), 0.3 * std::sin(a)};
    }
    const core::Vec2 off = centre + core::Vec2{0.3 * std::cos(6.0), 0.3 * std::sin(6.0)};
    return off + core::Vec2{0.0, std::min(t - 3.0, 4.0)};  // then north at 1 m/s
  };
  const auto tracked_from_start = [&](int window) {
    Params params;
    params.tracker.confirm_window = window;
    return walker_tracked_from(params, milling_then_walking, 7.5);
  };
  const double recent = tracked_from_start(Params{}.tracker.confirm_window);
  const double since_birth = tracked_from_start(static_cast<int>(kMaxConfirmWindow));
  std::printf("milled about for 3 s, then walked: tracked from %.1f s (%.1f s counting since birth)\n",
              recent, since_birth);
  EXPECT_GT(recent, 3.0);
  EXPECT_LT(recent, 5.5);
  EXPECT_TRUE(since_birth < 0.0 || since_birth > recent + 0.5) << "since birth: " << since_birth;
}

// Walking across the beams the legs are one behind the other: the near one hides part of the far one most
// of the time. Such a pair starts a track, so the walker is confirmed about half a second sooner.
TEST(TrackerSim, APairWithOneLegHiddenByTheOtherStartsATrack) {
  const auto tracked_from_start = [](bool hidden_pairs) {
    Params params;
    params.tracker.birth_from_leg_hidden_by_its_pair = hidden_pairs;
    return walker_tracked_from(params, line_walk({3.5, -2.5}, {3.5, 2.5}, 0.8), 6.0);
  };
  const double with_hidden = tracked_from_start(true);
  const double without = tracked_from_start(false);
  std::printf("walking across at 3.5 m: tracked from %.1f s (%.1f s without births from hidden pairs)\n",
              with_hidden, without);
  EXPECT_GT(with_hidden, 0.0);
  EXPECT_LT(with_hidden, 1.9);
  EXPECT_GT(without, with_hidden + 0.25);
}

// Walking towards the laser the legs are side by side, a pair in most scans: such a track is confirmed
// after confirm_min_travel_with_pairs (0.5 m) instead of confirm_min_travel (1 m).
TEST(TrackerSim, APersonShowingBothLegsIsConfirmedAfterAShorterWalk) {
  const auto tracked_from_start = [](double travel_with_pairs) {
    Params params;
    params.tracker.confirm_min_travel_with_pairs = travel_with_pairs;
    return walker_tracked_from(params, line_walk({4.5, 0.4}, {1.2, 0.4}, 0.8), 5.0);
  };
  const double with_pairs = tracked_from_start(Params{}.tracker.confirm_min_travel_with_pairs);
  const double without = tracked_from_start(0.0);
  std::printf("walking towards the laser: tracked from %.1f s (%.1f s with the 1 m walk for every track)\n",
              with_pairs, without);
  EXPECT_GT(with_pairs, 0.0);
  EXPECT_GT(without, with_pairs + 0.4);
}

TEST(TrackerSim, ClutterNeverBecomesAPerson) {
  auto tracker = std::make_unique<PersonTracker>();
  std::vector<Walker> none;
  const auto results = run(none, 30.0, *tracker, add_clutter);
  for (const ScanResult& r : results) {
    EXPECT_TRUE(r.people.empty()) << "ghost at t=" << r.t << " at " << r.people[0].position.x << ","
                                  << r.people[0].position.y;
  }
  EXPECT_GT(tracker->counters().static_legs, 0U);
}

TEST(TrackerSim, ClutterSeenFromAMovingRobotNeverBecomesAPerson) {
  auto tracker = std::make_unique<PersonTracker>();
  std::vector<Walker> none;
  // The robot drives 3 m at 0.3 m/s while turning slowly: clutter moves in the laser frame, not in odometry.
  const auto results = run(none, 10.0, *tracker, add_clutter, [](double t) {
    return core::Pose2{0.3 * t, 0.05 * t, 0.05 * t};
  });
  std::size_t with_people = 0;
  for (const ScanResult& r : results) {
    with_people += r.people.empty() ? 0 : 1;
  }
  EXPECT_EQ(with_people, 0U);
}

// The shipped classifier with the defaults (evidence confirms): someone standing still with both legs in view
// 1.5 m ahead is a person within a second; the travel rule alone never confirms them.
TEST(TrackerSim, APersonStandingStillIsConfirmedByTheEvidenceOfTheirLegs) {
  Params with_model;
  with_model.leg_model = &leg_model::builtin_leg_model();
  const auto standing = [](double) { return core::Vec2{1.5, 0.3}; };
  const double from = walker_tracked_from(with_model, standing, 5.0);
  std::printf("standing person tracked from %.1f s (shipped classifier)\n", from);
  EXPECT_GE(from, 0.0);
  EXPECT_LE(from, 1.0);
  EXPECT_LT(walker_tracked_from(Params{}, standing, 5.0), 0.0);  // hand-written legs, travel only
}

// Beyond evidence_max_range (3 m) a standing person is confirmed by evidence once both legs were seen in
// evidence_far_min_pairs scans; a far leg's shape alone (3-6 returns) does not confirm.
TEST(TrackerSim, APersonStandingStillAt4MetresIsConfirmedByTheirPairOfLegs) {
  Params with_model;
  with_model.leg_model = &leg_model::builtin_leg_model();
  const auto standing_far = [](double) { return core::Vec2{4.2, 0.4}; };
  const double from = walker_tracked_from(with_model, standing_far, 5.0);
  std::printf("standing person at 4.2 m tracked from %.1f s (shipped classifier)\n", from);
  EXPECT_GE(from, 0.0);
  EXPECT_LE(from, 1.5);
  Params near_only = with_model;
  near_only.tracker.evidence_far_range = near_only.tracker.evidence_max_range;
  EXPECT_LT(walker_tracked_from(near_only, standing_far, 5.0), 0.0);
}

// Side-on at 3.5 and 4.3 m (facing across the beams, shifting by a millimetre a second) the legs are one
// behind the other: one leg, or both as one blob, in scan after scan and seldom a pair. Such a steady far
// track is confirmed once it has legs in evidence_far_min_hits scans; with the pair rule alone it is not.
TEST(TrackerSim, APersonStandingSideOnAt4MetresIsConfirmedByASteadyTrack) {
  Params with_model;
  with_model.leg_model = &leg_model::builtin_leg_model();
  Params pairs_only = with_model;
  pairs_only.tracker.evidence_far_min_hits = 0;
  for (const double x : {3.5, 4.3}) {
    const auto side_on = [x](double t) { return core::Vec2{x, 0.2 + 0.001 * t}; };
    const double from = walker_tracked_from(with_model, side_on, 6.0);
    std::printf("side-on person at %.1f m tracked from %.1f s (shipped classifier)\n", x, from);
    EXPECT_GE(from, 1.9) << x << " m";  // not before 20 scans with legs
    EXPECT_LE(from, 3.0) << x << " m";
    EXPECT_LT(walker_tracked_from(pairs_only, side_on, 6.0), 0.0) << x << " m";
  }
}

// A far person hidden for half a second before their track is confirmed (someone walking between, or legs
// refused for a few scans): the tentative track keeps through tentative_far_miss_limit misses and is
// confirmed soon after they are seen again; dropped at its third miss, it starts again from zero.
TEST(TrackerSim, AFarTentativeTrackKeepsThroughAShortGap) {
  Params with_model;
  with_model.leg_model = &leg_model::builtin_leg_model();
  const auto confirmed_at = [&with_model](int far_miss_limit) {
    std::vector<Walker> walkers(1);
    walkers[0].path = [](double t) { return core::Vec2{4.3, 0.2 + 0.001 * t}; };  // side-on, as above
    Params params = with_model;
    params.tracker.tentative_far_miss_limit = far_miss_limit;
    auto tracker = std::make_unique<PersonTracker>(params);
    int scan = 0;
    const auto screen_from_1_to_1_5_s = [&scan](sim::Scene& scene) {
      const double t = kScanPeriod * scan++;
      if (t >= 1.0 - 1e-9 && t < 1.5 - 1e-9) {
        scene.segments.push_back({{2.0, -0.3}, {2.0, 0.7}});
      }
    };
    return tracked_from(run(walkers, 6.0, *tracker, screen_from_1_to_1_5_s), 0);
  };
  const double kept = confirmed_at(Params{}.tracker.tentative_far_miss_limit);
  const double restarted = confirmed_at(Params{}.tracker.tentative_miss_limit);
  std::printf("far person hidden 1.0-1.5 s: tracked from %.1f s (%.1f s when dropped at the third miss)\n",
              kept, restarted);
  EXPECT_GE(kept, 2.0);
  EXPECT_LE(kept, 3.0);
  EXPECT_TRUE(restarted < 0.0 || restarted > kept + 0.5) << "dropped at the third miss: " << restarted;
}

// ... and the furniture of the clutter room, seen from a standing and from a moving robot, does not add up
// to a person with the same classifier.
TEST(TrackerSim, ClutterStaysOutWithTheShippedClassifier) {
  Params with_model;
  with_model.leg_model = &leg_model::builtin_leg_model();
  std::vector<Walker> none;
  for (const bool moving : {false, true}) {
    auto tracker = std::make_unique<PersonTracker>(with_model);
    const auto results = run(none, 20.0, *tracker, add_clutter, [moving](double t) {
      return moving ? core::Pose2{0.3 * t, 0.05 * t, 0.05 * t} : core::Pose2{};
    });
    std::size_t with_people = 0;
    for (const ScanResult& r : results) {
      with_people += r.people.empty() ? 0 : 1;
    }
    EXPECT_EQ(with_people, 0U) << (moving ? "moving robot" : "standing robot");
  }
}

// Evidence across scans: two chair legs 0.35 m apart that glide through the tracker's frame together (the
// chair seen from a robot driving without odometry) keep their spacing scan after scan; without the
// rigid-pair rule their shape confirms them within a second, with it they are reported in far fewer scans.
// Slower than confirm_min_speed, so travel cannot confirm them either way.
std::size_t scans_with_a_person_beside_a_gliding_chair(const Params& params) {
  auto tracker = std::make_unique<PersonTracker>(params);
  std::vector<Walker> none;
  double t = 0.0;
  const auto results = run(none, 8.0, *tracker, [&t](sim::Scene& scene) {
    const core::Vec2 centre{1.2 + 0.25 * t, -0.8 + 0.1 * t};
    scene.circles.push_back({centre + core::Vec2{0.0, 0.175}, 0.05});
    scene.circles.push_back({centre - core::Vec2{0.0, 0.175}, 0.05});
    t += kScanPeriod;
  });
  std::size_t with_people = 0;
  for (const ScanResult& r : results) {
    with_people += r.people.empty() ? 0 : 1;
  }
  return with_people;
}

TEST(TrackerSim, ARigidPairCarriedThroughTheViewIsNotConfirmedByItsShape) {
  Params with_model;
  with_model.leg_model = &leg_model::builtin_leg_model();
  Params without_rule = with_model;
  without_rule.tracker.rigid_pair_max_change = 0.0;  // off
  const std::size_t without = scans_with_a_person_beside_a_gliding_chair(without_rule);
  const std::size_t with = scans_with_a_person_beside_a_gliding_chair(with_model);
  std::printf("gliding chair: a person in %zu scans without the rigid-pair rule, %zu with it (of 80)\n",
              without, with);
  EXPECT_GT(without, 60U);
  EXPECT_LT(2 * with, without);  // fewer than half: noise now and then makes a scan look non-rigid
}

// ... while a person walking at the same place, whose legs swing, is still confirmed by evidence alone.
TEST(TrackerSim, AWalkingPersonsSwingingLegsAreNotTakenForARigidPair) {
  Params evidence_only;
  evidence_only.leg_model = &leg_model::builtin_leg_model();
  evidence_only.tracker.confirm_by_travel = false;
  const double from = walker_tracked_from(evidence_only, line_walk({1.2, -0.8}, {2.4, 1.2}, 0.8), 4.0);
  std::printf("walking person tracked by evidence from %.1f s\n", from);
  EXPECT_GE(from, 0.0);
  EXPECT_LE(from, 1.5);
}

TEST(TrackerSim, CompensatesRobotMotionFromOdometry) {
  auto tracker = std::make_unique<PersonTracker>();
  std::vector<Walker> walkers(1);
  walkers[0].path = line_walk({4.0, -2.0}, {4.0, 2.0}, 0.8);
  const auto results = run(
      walkers, 5.0, *tracker, [](sim::Scene&) {},
      [](double t) {
        return core::Pose2{0.4 * t, 0.0, 0.1 * t};
      });
  int matched = 0;
  for (const ScanResult& r : results) {
    if (r.t < 2.0) {
      continue;
    }
    const PersonEstimate* e = nearest(r.people, r.truth[0], 0.3);
    ASSERT_NE(e, nullptr) << "lost at t=" << r.t;
    // In the odometry (world) frame the person walks north at 0.8 m/s whatever the robot does.
    EXPECT_NEAR(e->velocity.x, 0.0, 0.35);
    EXPECT_NEAR(e->velocity.y, 0.8, 0.35);
    ++matched;
  }
  EXPECT_GT(matched, 20);
}

// Counts, for each walker, how often the track id matched to it changes.
int identity_switches(const std::vector<ScanResult>& results, std::size_t walker, double from) {
  std::uint32_t last = 0;
  int switches = 0;
  for (const ScanResult& r : results) {
    if (r.t < from) {
      continue;
    }
    const PersonEstimate* e = nearest(r.people, r.truth[walker], 0.5);
    if (e == nullptr) {
      continue;
    }
    if (last != 0 && e->track_id != last) {
      ++switches;
    }
    last = e->track_id;
  }
  return switches;
}

// The paths cross with the centres 0.09 m apart at t = 2.5 s: the two tracks must not be merged into one.
TEST(TrackerSim, TwoPeopleCrossingKeepTheirIdentities) {
  auto tracker = std::make_unique<PersonTracker>();
  std::vector<Walker> walkers(2);
  walkers[0].path = line_walk({2.0, -2.5}, {2.0, 2.5}, 1.0);
  walkers[1].path = line_walk({3.2, 2.5}, {1.0, -2.5}, 1.1);
  const auto results = run(walkers, 5.0, *tracker, [](sim::Scene&) {});
  EXPECT_EQ(identity_switches(results, 0, 1.0), 0);
  EXPECT_EQ(identity_switches(results, 1, 1.0), 0);
  // Both are tracked most of the time after confirmation.
  int both = 0;
  for (const ScanResult& r : results) {
    if (r.t > 1.2 && nearest(r.people, r.truth[0], 0.3) != nullptr &&
        nearest(r.people, r.truth[1], 0.3) != nullptr) {
      ++both;
    }
  }
  EXPECT_GT(both, 25);
}

// A walk from a to b starting at `start`, a stop at b until `leave`, then on to c; at a before `start`.
std::function<core::Vec2(double)> walk_stop_walk(core::Vec2 a, core::Vec2 b, core::Vec2 c, double speed,
                                                 double start, double leave) {
  const auto first = line_walk(a, b, speed, start);
  const auto second = line_walk(b, c, speed, leave);
  return [=](double t) { return t < leave ? first(t) : second(t); };
}

// The ids matched to `walker` (within 0.3 m) in the scans of [from, to), in order, each once in a row.
std::vector<std::uint32_t> ids_of(const std::vector<ScanResult>& results, std::size_t walker, double from,
                                  double to) {
  std::vector<std::uint32_t> ids;
  for (const ScanResult& r : results) {
    const PersonEstimate* e = r.t >= from && r.t < to ? nearest(r.people, r.truth[walker], 0.3) : nullptr;
    if (e != nullptr && (ids.empty() || ids.back() != e->track_id)) {
      ids.push_back(e->track_id);
    }
  }
  return ids;
}

// Someone standing 2.2 m ahead is hidden for 1.5 s by a person who stops right in front of them: their
// track is dropped meanwhile, and the track born on them when they are seen again gets their id and is
// reported within a few scans (the memory of dropped tracks), instead of a new person confirmed at the
// 8th scan.
TEST(TrackerSim, APersonHiddenForAWhileComesBackWithTheirIdSoon) {
  struct Outcome {
    std::vector<std::uint32_t> ids;  // the standing person's, over the whole run
    int unreported_after = 0;        // scans from 4.0 s on (the other walks on) without them
  };
  const auto run_with = [](double memory_time) {
    Params params;
    params.leg_model = &leg_model::builtin_leg_model();
    params.tracker.memory_time = memory_time;
    auto tracker = std::make_unique<PersonTracker>(params);
    std::vector<Walker> walkers(2);
    walkers[0].path = [](double) { return core::Vec2{2.2, 0.2}; };
    // Walks in from the side, stands 0.9 m in front of the laser in the line of sight from 2.3 s to
    // 4.0 s, walks on.
    walkers[1].path = walk_stop_walk({0.9, -2.2}, {0.9, 0.08}, {0.9, 2.5}, 1.0, 0.0, 4.0);
    const auto results = run(walkers, 7.0, *tracker, [](sim::Scene&) {});
    Outcome o;
    o.ids = ids_of(results, 0, 0.0, 7.0);
    for (const ScanResult& r : results) {
      if (r.t >= 4.0 && nearest(r.people, r.truth[0], 0.3) == nullptr) {
        ++o.unreported_after;
      }
    }
    return o;
  };
  const Outcome with_memory = run_with(Params{}.tracker.memory_time);
  const Outcome without = run_with(0.0);
  std::printf("hidden 1.5 s: ids %zu, %d scans unreported after 4 s (without the memory: %zu ids, %d)\n",
              with_memory.ids.size(), with_memory.unreported_after, without.ids.size(),
              without.unreported_after);
  ASSERT_FALSE(with_memory.ids.empty());
  EXPECT_EQ(with_memory.ids.size(), 1U) << "the same person, the same id";
  EXPECT_GE(without.ids.size(), 2U) << "the occlusion must drop the track for this test to mean anything";
  EXPECT_LT(with_memory.unreported_after + 3, without.unreported_after);
}

// The memory gives an id back only where the remembered person can be: someone walking out of the view
// on one side is not the person walking in on the other side a second later.
TEST(TrackerSim, APersonEnteringTheViewElsewhereIsNotTheOneWhoLeft) {
  Params params;
  params.leg_model = &leg_model::builtin_leg_model();
  auto tracker = std::make_unique<PersonTracker>(params);
  std::vector<Walker> walkers(2);
  // Stands 1.6 m away on the right, then walks out of the 240 deg view behind the laser (at 4.2 s).
  walkers[0].path = line_walk({0.3, -1.6}, {-1.8, -1.6}, 1.0, 3.0);
  // Walks into the view from behind on the left at 5.5 s, 4.4 m from where the first one left.
  walkers[1].path = line_walk({-1.5, 2.8}, {1.4, 1.2}, 1.0, 5.5);
  const auto results = run(walkers, 9.0, *tracker, [](sim::Scene&) {});
  const auto left = ids_of(results, 0, 0.0, 9.0);
  const auto came = ids_of(results, 1, 5.5, 9.0);
  ASSERT_FALSE(left.empty());
  ASSERT_FALSE(came.empty());
  EXPECT_NE(came.front(), left.back());
  EXPECT_GT(tracker->counters().confirmations, 1U);
}

TEST(TrackerSim, PlayerIsKeptWhileSomeoneWalksBetween) {
  auto tracker = std::make_unique<PersonTracker>();
  std::vector<Walker> walkers(2);
  walkers[0].path = line_walk({1.8, -1.8}, {1.8, 0.0}, 0.8);       // the player walks up, stands
  walkers[1].path = line_walk({1.0, -3.0}, {1.0, 3.0}, 1.2, 3.0);  // a passer-by walks between
  const auto results = run(walkers, 9.0, *tracker, [](sim::Scene&) {});
  std::uint32_t player = 0;
  for (const ScanResult& r : results) {
    for (const PersonEstimate& p : r.people) {
      if (p.is_player) {
        if (player == 0) {
          player = p.track_id;
          EXPECT_LT(core::distance(p.position, r.truth[0]), 0.3) << "the player is the one who came";
        }
        EXPECT_EQ(p.track_id, player) << "player changed at t=" << r.t;
      }
    }
  }
  EXPECT_NE(player, 0U);
  ASSERT_NE(tracker->player(), nullptr);
  EXPECT_EQ(tracker->player()->track_id, player);
  EXPECT_LT(core::distance(tracker->player()->position, results.back().truth[0]), 0.3);
}

TEST(TrackerSim, WalkingPlayerPassingAPostIsNotCapturedByIt) {
  auto tracker = std::make_unique<PersonTracker>();
  std::vector<Walker> walkers(1);
  walkers[0].path = line_walk({1.5, -2.0}, {1.5, 2.5}, 1.0);  // passes 0.1 m from the post's surface
  const auto post = [](sim::Scene& scene) { scene.circles.push_back({{1.78, 0.6}, 0.12}); };
  const auto results = run(walkers, 5.5, *tracker, post);
  const ScanResult& last = results.back();
  ASSERT_NE(tracker->player(), nullptr);
  EXPECT_LT(core::distance(tracker->player()->position, last.truth[0]), 0.3)
      << "player at " << tracker->player()->position.x << "," << tracker->player()->position.y;
}

// The acceptance test of issue 4, with the defaults. Without the turn rate and the legs model (the straight
// constant-velocity filter of 1.5 / 0.08 / 0.18): position RMS 0.30 m, heading RMS 47 deg and an identity
// switch at the second pillar (docs/perception.md).
// Runs the figure-eight acceptance walk with `params` (the defaults, with or without the leg classifier).
void figure_eight(const Params& params, const char* what) {
  auto tracker = std::make_unique<PersonTracker>(params);
  // Gerono lemniscate centred 2.2 m ahead, 2.4 m by 1.2 m, walked at 1 m/s by arc length.
  constexpr double kA = 1.2;
  std::vector<double> arc_t;
  std::vector<core::Vec2> arc_p;
  double s = 0.0;
  core::Vec2 prev{2.2, 0.0};
  for (int i = 0; i <= 20000; ++i) {
    const double u = core::kTwoPi * 2.0 * i / 20000.0;  // two laps
    const core::Vec2 p{2.2 + kA * std::sin(u), kA * std::sin(u) * std::cos(u)};
    s += core::distance(p, prev);
    prev = p;
    arc_t.push_back(s);  // 1 m/s: time = arc length
    arc_p.push_back(p);
  }
  std::vector<Walker> walkers(1);
  walkers[0].path = [arc_t, arc_p](double t) {
    const auto it = std::lower_bound(arc_t.begin(), arc_t.end(), t);
    return arc_p[std::min<std::size_t>(static_cast<std::size_t>(it - arc_t.begin()), arc_p.size() - 1)];
  };
  // Two pillars that the walk passes behind.
  const auto pillars = [](sim::Scene& scene) {
    scene.circles.push_back({{1.3, 0.35}, 0.12});
    scene.circles.push_back({{1.6, -0.5}, 0.10});
  };
  const double duration = std::min(arc_t.back(), 30.0);
  const auto results = run(walkers, duration, *tracker, pillars);
  double pos_sq = 0.0;
  double heading_sq = 0.0;
  int n = 0;
  int missing = 0;
  for (const ScanResult& r : results) {
    if (r.t < 2.0) {
      continue;
    }
    const PersonEstimate* e = nearest(r.people, r.truth[0], 0.75);
    if (e == nullptr) {
      ++missing;
      continue;
    }
    pos_sq += (e->position - r.truth[0]).squared_norm();
    const double dh = core::angle_difference(e->heading, r.truth_heading[0]);
    heading_sq += dh * dh;
    ++n;
  }
  ASSERT_GT(n, 0) << what;
  const double pos_rms = std::sqrt(pos_sq / n);
  const double heading_rms_deg = core::rad_to_deg(std::sqrt(heading_sq / n));
  std::printf(
      "figure-eight (%s): %d scans scored, %d without a track, position RMS %.3f m, heading RMS %.1f deg\n",
      what, n, missing, pos_rms, heading_rms_deg);
  EXPECT_LT(pos_rms, 0.10) << what;
  EXPECT_LT(heading_rms_deg, 20.0) << what;
  EXPECT_LT(missing, n / 20) << what;
  EXPECT_EQ(identity_switches(results, 0, 2.0), 0) << what;
}

TEST(TrackerSim, FigureEightAtOneMetrePerSecondWithOcclusions) {
  Params shipped;
  shipped.leg_model = &leg_model::builtin_leg_model();
  figure_eight(shipped, "shipped classifier");
  figure_eight(Params{}, "hand-written legs");
}

// The shape of an outdoor following run: a robot follows one person at about 1 m with a narrow view
// (+-0.6 rad, 196 URG-04LX beams), no odometry, nothing else in front of it but a far wall now and then.
// The person walks a rounded square at 1 m/s (with a stop), so the laser frame moves and turns under the
// tracker; it must find them by the evidence of their legs and keep one id.
TEST(TrackerSim, AFollowedPersonIsKeptInANarrowViewWithoutOdometry) {
  Params params;
  params.leg_model = &leg_model::builtin_leg_model();
  auto tracker = std::make_unique<PersonTracker>(params);
  sim::LaserParams laser;
  laser.steps = 196;
  laser.angle_min = -0.6;
  laser.sigma_near = 0.01;
  laser.sigma_relative = 0.0;
  laser.dropout = 0.02;
  sim::LaserModel caster(laser, 11);
  // A rounded square of 3 m sides in a 10 m x 8 m room, walked by arc length at 1 m/s, standing 2 s at 8 s.
  std::vector<double> arc_s;
  std::vector<core::Vec2> arc_p;
  double length = 0.0;
  core::Vec2 prev;
  for (int i = 0; i <= 4000; ++i) {
    const double u = core::kTwoPi * i / 4000.0;
    const double c = std::cos(u);
    const double sn = std::sin(u);
    // A superellipse |x|^4 + |y|^4 = 1: straight sides joined by turns of about 0.5 m radius.
    const core::Vec2 p{3.0 + 1.5 * std::copysign(std::sqrt(std::abs(c)), c),
                       1.5 * std::copysign(std::sqrt(std::abs(sn)), sn)};
    if (i > 0) {
      length += core::distance(p, prev);
    }
    prev = p;
    arc_s.push_back(length);
    arc_p.push_back(p);
  }
  const auto at_arc = [&](double s_along) {
    const double wrapped = std::fmod(std::max(s_along, 0.0), length);
    const auto it = std::lower_bound(arc_s.begin(), arc_s.end(), wrapped);
    return arc_p[std::min<std::size_t>(static_cast<std::size_t>(it - arc_s.begin()), arc_p.size() - 1)];
  };
  const auto walked = [](double t) { return t < 8.0 ? t : (t < 10.0 ? 8.0 : t - 2.0); };
  sim::WalkingPerson body;
  auto scan = std::make_unique<core::LaserScan>();
  int scored = 0;
  int matched = 0;
  int others = 0;
  int switches = 0;
  std::uint32_t id = 0;
  for (double t = 0.0; t < 30.0; t += kScanPeriod) {
    const double s_along = walked(t) + 1.0;  // the robot starts 1 m behind on the path
    const core::Vec2 person = at_arc(s_along);
    const core::Vec2 ahead = at_arc(s_along + 0.05) - at_arc(s_along - 0.05);
    const bool standing = t >= 8.0 && t < 10.0;
    body.set_state(person, ahead.angle(), standing ? 0.0 : 1.0);
    const core::Vec2 robot = at_arc(s_along - 1.0);
    const core::Pose2 laser_pose{robot.x, robot.y, (person - robot).angle()};
    sim::Scene scene;
    add_room(scene);
    body.add_to(scene);
    caster.scan_from(laser_pose, scene.segments, scene.circles,
                     core::time_from_ns(static_cast<std::int64_t>(1e9 + t * 1e9)), *scan);
    ASSERT_EQ(tracker->process(*scan, core::Pose2{}), ScanStatus::kOk);  // no odometry: the laser frame
    if (t < 1.5) {
      continue;
    }
    ++scored;
    const core::Vec2 truth = laser_pose.inverse_transform(person);
    const std::vector<PersonEstimate> people(tracker->people().begin(), tracker->people().end());
    const PersonEstimate* e = nearest(people, truth, 0.3);
    others += static_cast<int>(people.size()) - (e != nullptr ? 1 : 0);
    if (e == nullptr) {
      continue;
    }
    ++matched;
    if (id != 0 && e->track_id != id) {
      ++switches;
    }
    id = e->track_id;
  }
  std::printf("followed in a narrow view: %d of %d scans matched, %d switches, %d other people reported\n",
              matched, scored, switches, others);
  EXPECT_GE(matched, scored * 97 / 100);
  EXPECT_EQ(switches, 0);
  EXPECT_LE(others, scored / 20);
}

TEST(TrackerSim, ProcessingAScanAllocatesNothing) {
  // Scans are cast first (the scenes allocate); only the tracker runs inside the scope.
  sim::LaserParams laser;
  laser.sigma_relative = 0.0;
  laser.dropout = 0.0;
  sim::LaserModel caster(laser, 3);
  std::vector<core::LaserScan> scans(80);
  std::vector<Walker> walkers(5);
  for (std::size_t i = 0; i < walkers.size(); ++i) {
    const double y0 = -2.0 + 0.9 * static_cast<double>(i);
    walkers[i].path = line_walk({1.0 + 0.6 * static_cast<double>(i), y0}, {4.0, -y0}, 0.9);
  }
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const double t = 0.1 * static_cast<double>(k);
    sim::Scene scene;
    add_room(scene);
    add_clutter(scene);
    for (Walker& w : walkers) {
      w.body.set_state(w.path(t), 0.0, 0.9);
      w.body.add_to(scene);
    }
    caster.scan_from({}, scene.segments, scene.circles,
                     core::time_from_ns(static_cast<std::int64_t>((1.0 + t) * 1e9)), scans[k]);
  }
  Params shipped;
  shipped.leg_model = &leg_model::builtin_leg_model();  // built (and parsed) before the scope
  for (const Params& params : {Params{}, shipped}) {
    auto tracker = std::make_unique<PersonTracker>(params);
    for (std::size_t k = 0; k < 10; ++k) {
      ASSERT_EQ(tracker->process(scans[k], {}), ScanStatus::kOk);
    }
    const test::AllocationScope scope;
    for (std::size_t k = 10; k < scans.size(); ++k) {
      ASSERT_EQ(tracker->process(scans[k], {0.01 * static_cast<double>(k), 0.0, 0.0}), ScanStatus::kOk);
    }
    EXPECT_EQ(scope.allocations(), 0U)
        << (params.leg_model != nullptr ? "with" : "without") << " the classifier";
    EXPECT_GT(tracker->track_count(), 0U);
  }
}

TEST(TrackerSim, RejectsBadScansWithAReason) {
  auto tracker = std::make_unique<PersonTracker>();
  auto scan = std::make_unique<core::LaserScan>();
  EXPECT_EQ(tracker->process(*scan, {}), ScanStatus::kBadGeometry);  // no beams
  scan->count = 10;
  scan->angle_increment = 0.01;
  scan->stamp = core::time_from_ns(100);
  EXPECT_EQ(tracker->process(*scan, {}), ScanStatus::kOk);
  EXPECT_EQ(tracker->process(*scan, {}), ScanStatus::kTimeNotIncreasing);
  scan->angle_increment = NAN;
  scan->stamp = core::time_from_ns(200);
  EXPECT_EQ(tracker->process(*scan, {}), ScanStatus::kBadGeometry);
  EXPECT_EQ(tracker->counters().rejected_scans, 3U);
}

}  // namespace
}  // namespace robogame::perception

// The face's choice of situation, expression and frame from the game's state and events.
#include <gtest/gtest.h>

#include <cstdint>

#include "app/face/face_file.hpp"
#include "firmware/face/face.hpp"
#include "test/support/alloc_counter.hpp"

namespace robogame::face {
namespace {

core::TimePoint at_ms(std::int64_t ms) {
  return core::time_from_ns(1'000'000'000 + ms * 1'000'000);
}

FaceTable shipped() {
  FaceTable t;
  EXPECT_TRUE(face_file::parse_face_text(face_file::builtin_face_text(), t).empty());
  return t;
}

game::GameEvent state_change(game::State from, game::State to) {
  game::GameEvent e;
  e.kind = game::EventKind::kStateChanged;
  e.from = from;
  e.to = to;
  return e;
}

game::GameEvent result_event(game::EventKind kind, game::Result r) {
  game::GameEvent e;
  e.kind = kind;
  e.result = r;
  return e;
}

TEST(Face, StatesMapToTheirSituations) {
  const FaceTable t = shipped();
  Face f(t);
  FaceInputs in;
  in.now = at_ms(0);
  EXPECT_EQ(f.situation(in), Situation::kRoaming);
  in.state = game::State::kApproach;
  EXPECT_EQ(f.situation(in), Situation::kOffering);
  in.state = game::State::kAvoid;
  EXPECT_EQ(f.situation(in), Situation::kBallTaken);
  in.avoid_ends_game = true;
  EXPECT_EQ(f.situation(in), Situation::kBallReturned);
  in.state = game::State::kEvaluate;
  in.person_present = true;
  in.person_distance_m = 0.9;
  EXPECT_EQ(f.situation(in), Situation::kEvaluatingClose);
  in.person_distance_m = 1.25;  // inside the hysteresis band: stays close
  EXPECT_EQ(f.situation(in), Situation::kEvaluatingClose);
  in.person_distance_m = 1.4;
  EXPECT_EQ(f.situation(in), Situation::kEvaluatingFar);
  in.person_distance_m = 1.15;  // band again: stays far
  EXPECT_EQ(f.situation(in), Situation::kEvaluatingFar);
  in.person_present = false;  // not seen: the last decision holds
  EXPECT_EQ(f.situation(in), Situation::kEvaluatingFar);
}

TEST(Face, EventsShowForTheirHoldTimeAndTheStrongestWins) {
  const FaceTable t = shipped();
  Face f(t);
  FaceInputs in;
  in.now = at_ms(0);
  in.state = game::State::kApproach;
  const game::GameEvent found = state_change(game::State::kRoam, game::State::kApproach);
  in.events = {&found, 1};
  EXPECT_EQ(f.situation(in), Situation::kPersonFound);
  in.events = {};
  in.now = at_ms(1999);
  EXPECT_EQ(f.situation(in), Situation::kPersonFound);
  in.now = at_ms(2000);
  EXPECT_EQ(f.situation(in), Situation::kOffering);

  // Abandoned game: game ended and the state change in one tick -> player lost, then roaming.
  in.state = game::State::kRoam;
  const game::GameEvent lost[] = {result_event(game::EventKind::kGameEnded, game::Result::kAbandoned),
                                  state_change(game::State::kEvaluate, game::State::kRoam)};
  in.events = lost;
  EXPECT_EQ(f.situation(in), Situation::kPlayerLost);
  in.events = {};
  in.now = at_ms(4100);
  EXPECT_EQ(f.situation(in), Situation::kRoaming);

  // A lost period, then a won one: returned replaces lost at once.
  in.state = game::State::kEvaluate;
  const game::GameEvent negative = result_event(game::EventKind::kPeriodEnded, game::Result::kNegative);
  in.events = {&negative, 1};
  EXPECT_EQ(f.situation(in), Situation::kPeriodLost);
  in.state = game::State::kAvoid;
  in.avoid_ends_game = true;
  const game::GameEvent positive = result_event(game::EventKind::kPeriodEnded, game::Result::kPositive);
  in.events = {&positive, 1};
  in.now = at_ms(4200);
  EXPECT_EQ(f.situation(in), Situation::kBallReturned);
}

TEST(Face, AStopReasonShowsAsFaultOnlyAfterTheDelayAndPauseWins) {
  const FaceTable t = shipped();
  Face f(t);
  FaceInputs in;
  in.now = at_ms(0);
  in.stop_reasons = 1;
  EXPECT_EQ(f.situation(in), Situation::kRoaming);
  in.now = at_ms(299);
  EXPECT_EQ(f.situation(in), Situation::kRoaming);
  in.now = at_ms(300);
  EXPECT_EQ(f.situation(in), Situation::kFault);
  in.paused = true;
  EXPECT_EQ(f.situation(in), Situation::kPaused);
  in.paused = false;
  in.stop_reasons = 0;
  in.now = at_ms(320);
  EXPECT_EQ(f.situation(in), Situation::kRoaming);
}

TEST(Face, FramesAdvanceByTheirHoldTimesLoopingOrStoppingOnTheLast) {
  const FaceTable t = shipped();
  Face f(t);
  FaceOutput out;
  FaceInputs in;
  in.now = at_ms(0);
  f.step(in, out);
  const FaceExpression& looking = t.expressions[t.find("looking")];
  ASSERT_EQ(out.expression, t.find("looking"));
  EXPECT_EQ(out.frame, 0);
  EXPECT_EQ(out.bitmap, looking.frames[0].bitmap);
  std::int64_t t_ms = 0;
  for (std::uint8_t k = 1; k < looking.frame_count; ++k) {
    t_ms += looking.frames[k - 1].hold_ms;
    in.now = at_ms(t_ms - 1);
    f.step(in, out);
    EXPECT_EQ(out.frame, k - 1);
    in.now = at_ms(t_ms);
    f.step(in, out);
    EXPECT_EQ(out.frame, k);
  }
  in.now = at_ms(t_ms + looking.frames[looking.frame_count - 1].hold_ms);
  f.step(in, out);
  EXPECT_EQ(out.frame, 0) << "looking loops";

  // `taken` plays once: the grown smile stays.
  const std::uint8_t taken = t.find("taken");
  ASSERT_FALSE(t.expressions[taken].loop);
  in.state = game::State::kAvoid;
  in.now = at_ms(100000);
  f.step(in, out);
  EXPECT_EQ(out.expression, taken);
  in.now = at_ms(110000);
  f.step(in, out);
  EXPECT_EQ(out.frame, t.expressions[taken].frame_count - 1);
  in.now = at_ms(120000);
  f.step(in, out);
  EXPECT_EQ(out.frame, t.expressions[taken].frame_count - 1);
}

TEST(Face, ChangesCountOnlyNewBitmaps) {
  const FaceTable t = shipped();
  Face f(t);
  FaceOutput out;
  FaceInputs in;
  in.now = at_ms(0);
  f.step(in, out);
  EXPECT_EQ(out.changes, 1U);
  for (int ms = 20; ms < 1500; ms += 20) {
    in.now = at_ms(ms);
    f.step(in, out);
  }
  EXPECT_EQ(out.changes, 1U) << "the first frame holds 1.5 s";
  in.now = at_ms(1500);
  f.step(in, out);
  EXPECT_EQ(out.changes, 2U);
}

TEST(Face, AnEmptyTableIsDark) {
  const FaceTable t;
  Face f(t);
  FaceOutput out;
  FaceInputs in;
  f.step(in, out);
  EXPECT_EQ(out.expression, kNoExpression);
  EXPECT_EQ(out.bitmap, Bitmap{});
}

TEST(Face, EveryShippedFrameNamesItsExpression) {
  // The rig decodes the chip's RAM back to names: no frame may appear in two expressions.
  const FaceTable t = shipped();
  for (std::uint8_t e = 0; e < t.expression_count; ++e) {
    for (std::uint8_t k = 0; k < t.expressions[e].frame_count; ++k) {
      std::uint8_t found_e = 0;
      std::uint8_t found_k = 0;
      ASSERT_TRUE(find_frame(t, t.expressions[e].frames[k].bitmap, found_e, found_k));
      EXPECT_EQ(found_e, e) << t.name_of(e) << " frame " << int{k};
    }
  }
  for (std::size_t s = 0; s < kSituationCount; ++s) {
    EXPECT_NE(t.expression_of[s], kNoExpression) << to_string(static_cast<Situation>(s));
  }
}

TEST(Face, StepIsBoundedAndAllocatesNothing) {
  const FaceTable t = shipped();
  Face f(t);
  FaceOutput out;
  FaceInputs in;
  game::GameEvent events[game::kMaxEventsPerTick];
  for (auto& e : events) {
    e = result_event(game::EventKind::kPeriodEnded, game::Result::kNegative);
  }
  const test::AllocationScope scope;
  for (int k = 0; k < 100000; ++k) {
    in.now = at_ms(k * 20);
    in.state = static_cast<game::State>(k / 500 % 4);
    in.person_present = true;
    in.person_distance_m = (k % 300) / 100.0;
    in.stop_reasons = (k / 1000 % 3 == 0) ? 1U : 0U;
    in.paused = k / 7000 % 5 == 0;
    in.events = k % 97 == 0 ? std::span<const game::GameEvent>(events) : std::span<const game::GameEvent>();
    f.step(in, out);
  }
  EXPECT_EQ(scope.allocations(), 0U);
}

}  // namespace
}  // namespace robogame::face

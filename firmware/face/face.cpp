#include "firmware/face/face.hpp"

namespace robogame::face {
namespace {

constexpr std::array<const char*, kSituationCount> kSituationNames = {
    "roaming",          "person_found",   "offering",      "ball_taken",
    "evaluating_close", "evaluating_far", "ball_returned", "period_lost",
    "player_lost",      "fault",          "paused"};

// Which of two transient situations of one tick wins: the later in the game's story, losing before winning.
int transient_rank(Situation s) {
  switch (s) {
    case Situation::kPersonFound:
      return 1;
    case Situation::kBallTaken:
      return 2;
    case Situation::kBallReturned:
      return 3;
    case Situation::kPeriodLost:
      return 4;
    case Situation::kPlayerLost:
      return 5;
    default:
      return 0;
  }
}

// The transient situation an event starts, if any (rank 0 = none).
Situation transient_of(const game::GameEvent& e) {
  using game::EventKind;
  using game::Result;
  using game::State;
  switch (e.kind) {
    case EventKind::kStateChanged:
      if (e.from == State::kRoam && e.to == State::kApproach) {
        return Situation::kPersonFound;
      }
      if (e.from == State::kApproach && e.to == State::kRoam) {
        return Situation::kPlayerLost;  // gone before taking the ball
      }
      break;
    case EventKind::kGameStarted:
      return Situation::kBallTaken;
    case EventKind::kPeriodEnded:
      return e.result == Result::kPositive ? Situation::kBallReturned : Situation::kPeriodLost;
    case EventKind::kGameEnded:
      if (e.result == Result::kAbandoned) {
        return Situation::kPlayerLost;
      }
      break;
    default:
      break;
  }
  return Situation::kRoaming;
}

core::Duration ms(std::uint16_t v) {
  return std::chrono::milliseconds(v);
}

}  // namespace

const char* to_string(Situation s) {
  const auto i = static_cast<std::size_t>(s);
  return i < kSituationCount ? kSituationNames[i] : "?";
}

bool situation_from_string(std::string_view name, Situation& out) {
  for (std::size_t i = 0; i < kSituationCount; ++i) {
    if (name == kSituationNames[i]) {
      out = static_cast<Situation>(i);
      return true;
    }
  }
  return false;
}

std::uint8_t FaceTable::find(std::string_view name) const {
  for (std::uint8_t i = 0; i < expression_count; ++i) {
    if (expressions[i].name_view() == name) {
      return i;
    }
  }
  return kNoExpression;
}

std::string_view FaceTable::name_of(std::uint8_t expression) const {
  return expression < expression_count ? expressions[expression].name_view() : std::string_view();
}

bool find_frame(const FaceTable& table, const Bitmap& bitmap, std::uint8_t& expression, std::uint8_t& frame) {
  for (std::uint8_t e = 0; e < table.expression_count; ++e) {
    const FaceExpression& x = table.expressions[e];
    for (std::uint8_t f = 0; f < x.frame_count; ++f) {
      if (x.frames[f].bitmap == bitmap) {
        expression = e;
        frame = f;
        return true;
      }
    }
  }
  return false;
}

Situation Face::situation(const FaceInputs& in) {
  // Transient situations: the strongest of this tick's events replaces the one shown.
  Situation strongest = Situation::kRoaming;
  for (const game::GameEvent& e : in.events) {
    const Situation s = transient_of(e);
    if (transient_rank(s) > transient_rank(strongest)) {
      strongest = s;
    }
  }
  if (transient_rank(strongest) > 0) {
    transient_active_ = true;
    transient_ = strongest;
    transient_until_ = in.now + ms(table_.event_hold_ms);
  } else if (transient_active_ && in.now >= transient_until_) {
    transient_active_ = false;
  }

  // Close or far, with hysteresis so that a player standing at the threshold does not make it flicker.
  if (in.person_present) {
    const double close_m = table_.close_distance_mm / 1000.0;
    const double band_m = table_.distance_hysteresis_mm / 1000.0;
    if (close_ && in.person_distance_m > close_m + band_m) {
      close_ = false;
    } else if (!close_ && in.person_distance_m < close_m - band_m) {
      close_ = true;
    }
  }

  // A stop reason shows only once it has held for fault_delay: one stale tick is not a fault.
  if (in.stop_reasons != 0U) {
    if (!stopped_) {
      stopped_ = true;
      stopped_since_ = in.now;
    }
  } else {
    stopped_ = false;
  }

  if (in.paused) {
    return Situation::kPaused;
  }
  if (stopped_ && in.now - stopped_since_ >= ms(table_.fault_delay_ms)) {
    return Situation::kFault;
  }
  if (transient_active_) {
    return transient_;
  }
  switch (in.state) {
    case game::State::kRoam:
      return Situation::kRoaming;
    case game::State::kApproach:
      return Situation::kOffering;
    case game::State::kAvoid:
      return in.avoid_ends_game ? Situation::kBallReturned : Situation::kBallTaken;
    case game::State::kEvaluate:
      return close_ ? Situation::kEvaluatingClose : Situation::kEvaluatingFar;
  }
  return Situation::kRoaming;
}

void Face::step(const FaceInputs& in, FaceOutput& out) {
  const Situation s = situation(in);
  const std::uint8_t wanted = table_.expression_of[static_cast<std::size_t>(s)];
  const bool usable = wanted < table_.expression_count && table_.expressions[wanted].frame_count > 0;
  const std::uint8_t expression = usable ? wanted : kNoExpression;
  if (!started_ || expression != expression_) {
    started_ = true;
    expression_ = expression;
    frame_ = 0;
    frame_since_ = in.now;
  } else if (expression_ != kNoExpression) {
    // Advance through the frames whose time is up; at most one round per tick (a long pause skips).
    const FaceExpression& x = table_.expressions[expression_];
    for (std::size_t n = 0; n < kMaxFrames; ++n) {
      const core::Duration hold = ms(x.frames[frame_].hold_ms);
      if (in.now - frame_since_ < hold) {
        break;
      }
      if (frame_ + 1U < x.frame_count) {
        ++frame_;
      } else if (x.loop) {
        frame_ = 0;
      } else {
        break;  // the last frame stays
      }
      frame_since_ += hold;
    }
    if (in.now - frame_since_ >= ms(x.frames[frame_].hold_ms) && x.loop) {
      frame_since_ = in.now;  // still behind after a round: start the frame afresh rather than race
    }
  }
  const Bitmap bitmap =
      expression_ == kNoExpression ? Bitmap{} : table_.expressions[expression_].frames[frame_].bitmap;
  if (bitmap != bitmap_) {
    bitmap_ = bitmap;
    ++changes_;
  }
  out.situation = s;
  out.expression = expression_;
  out.frame = frame_;
  out.bitmap = bitmap_;
  out.changes = changes_;
}

}  // namespace robogame::face

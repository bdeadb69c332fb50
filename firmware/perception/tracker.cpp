#include "firmware/perception/tracker.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/core/angles.hpp"
#include "firmware/perception/leg_model.hpp"

namespace robogame::perception {

namespace {

constexpr double kForbidden = 1e6;  // cost of an assignment outside the gate

// A person's position, velocity and their covariances from a track's filter.
void set_from_filter(const ConstantVelocityKalman& filter, PersonEstimate& out) {
  out.position = filter.position();
  out.velocity = filter.velocity();
  const auto& P = filter.covariance();
  out.position_variance_xx = P(0, 0);
  out.position_variance_xy = P(0, 1);
  out.position_variance_yy = P(1, 1);
  out.velocity_variance_xx = P(2, 2);
  out.velocity_variance_xy = P(2, 3);
  out.velocity_variance_yy = P(3, 3);
}

}  // namespace

PersonTracker::PersonTracker(const Params& params) {
  reset(params);
}

void PersonTracker::reset(const Params& params) {
  params_ = params;
  static_map_.set_params(params.static_map);
  static_map_.clear();
  for (Track& t : tracks_) {
    t = Track{};
  }
  memory_.fill(RememberedTrack{});
  people_.clear();
  legs_.clear();
  have_scan_ = false;
  player_id_ = 0;
  player_lost_ = false;
}

std::size_t PersonTracker::track_count() const {
  return static_cast<std::size_t>(
      std::count_if(tracks_.begin(), tracks_.end(), [](const Track& t) { return t.active; }));
}

const PersonEstimate* PersonTracker::player() const {
  for (const PersonEstimate& p : people_) {
    if (p.is_player) {
      return &p;
    }
  }
  return nullptr;
}

bool PersonTracker::select_player(std::uint32_t track_id) {
  for (const Track& t : tracks_) {
    if (t.active && t.confirmed && t.id == track_id) {
      player_id_ = track_id;
      player_lost_ = false;
      for (PersonEstimate& p : people_) {
        p.is_player = p.track_id == track_id;
      }
      return true;
    }
  }
  return false;
}

PersonEstimate PersonTracker::predicted_at(const PersonEstimate& person, core::TimePoint now) const {
  ConstantVelocityKalman filter;
  core::TimePoint since = person.stamp;
  double turn_rate = 0.0;
  const Track* own = nullptr;
  for (const Track& t : tracks_) {
    if (t.active && t.confirmed && person.track_id != 0 && t.id == person.track_id &&
        t.stamp == person.stamp) {
      own = &t;
      break;
    }
  }
  if (own != nullptr) {
    // The filter was predicted to the latest scan even when that scan missed the track, so its state
    // belongs to that scan's time, not to the estimate's stamp (the last scan that measured it).
    filter = own->filter;
    since = last_stamp_;
    turn_rate = own->turn_rate;
  } else {
    // An unknown velocity is taken as standing rather than spreading NaN into the position.
    const bool velocity_known = std::isfinite(person.velocity.x) && std::isfinite(person.velocity.y);
    const core::Vec2 v = velocity_known ? person.velocity : core::Vec2{};
    ConstantVelocityKalman::State x;
    x << person.position.x, person.position.y, v.x, v.y;
    ConstantVelocityKalman::Covariance P = ConstantVelocityKalman::Covariance::Zero();
    P(0, 0) = person.position_variance_xx;
    P(0, 1) = P(1, 0) = person.position_variance_xy;
    P(1, 1) = person.position_variance_yy;
    P(2, 2) = person.velocity_variance_xx;
    P(2, 3) = P(3, 2) = person.velocity_variance_xy;
    P(3, 3) = person.velocity_variance_yy;
    filter.set(x, P);
  }
  PersonEstimate out = person;
  if (now <= since) {
    return out;
  }
  filter.predict(core::to_seconds(now - since), params_.tracker.kalman.sigma_acceleration, turn_rate);
  set_from_filter(filter, out);
  if (person.heading_from_motion && out.velocity.norm() > params_.tracker.heading_min_speed) {
    out.heading = out.velocity.angle();
  }
  return out;
}

int PersonTracker::miss_limit(const Track& t) const {
  const TrackerParams& tp = params_.tracker;
  if (!t.confirmed) {
    // Far legs come and go (3-6 returns, refused or merged now and then): a far tentative track that has
    // gathered evidence keeps it through a few more misses, towards evidence_far_min_hits. Not without
    // evidence: kept longer, travel alone confirmed a corridor ghost (breezyslam_exp1, hand-written legs).
    const bool far = core::distance(t.filter.position(), laser_pose_.position) > tp.evidence_max_range;
    return far && by_evidence() && t.confidence >= 0.0
               ? std::max(tp.tentative_miss_limit, tp.tentative_far_miss_limit)
               : tp.tentative_miss_limit;
  }
  return t.id == player_id_ ? params_.player.player_miss_limit : tp.confirmed_miss_limit;
}

bool PersonTracker::leg_is_static(std::size_t leg) const {
  if (!params_.static_map.enabled) {
    return false;
  }
  const LegCandidate& l = legs_[leg];
  int on_static = 0;
  for (std::size_t i = l.first; i <= l.last; ++i) {
    if (static_map_.is_static(points_odom_[i])) {
      ++on_static;
    }
  }
  const int n = static_cast<int>(l.last - l.first) + 1;
  return static_cast<double>(on_static) > params_.static_map.max_static_fraction * n;
}

double PersonTracker::leg_evidence(std::size_t leg) const {
  const TrackerParams& tp = params_.tracker;
  const double shape = std::clamp(legs_[leg].log_odds, -tp.leg_evidence_cap, tp.leg_evidence_cap);
  return shape - (leg_static_[leg] ? tp.static_leg_evidence : 0.0);
}

bool PersonTracker::is_rigid_pair(const Track& t, double previous_spacing, double spacing) const {
  // Evidence across scans: a pair that moves but keeps its spacing is one rigid object moved by the
  // robot's own motion (TrackerParams::rigid_pair_evidence).
  const TrackerParams& tp = params_.tracker;
  return previous_spacing >= 0.0 && spacing >= 0.0 && t.filter.velocity().norm() > tp.rigid_pair_min_speed &&
         std::abs(spacing - previous_spacing) < tp.rigid_pair_max_change;
}

ScanStatus PersonTracker::process(const core::LaserScan& scan, const core::Pose2& odometry) {
  if (!trig_.prepare(scan)) {
    ++counters_.rejected_scans;
    return ScanStatus::kBadGeometry;
  }
  if (have_scan_ && scan.stamp <= last_stamp_) {
    ++counters_.rejected_scans;
    return ScanStatus::kTimeNotIncreasing;
  }
  double dt = 0.0;
  if (have_scan_) {
    dt = core::to_seconds(scan.stamp - last_stamp_);
    if (dt > params_.tracker.max_scan_interval) {
      // Too long without scans for the motion model to mean anything: start over (the static map is in
      // the odometry frame and stays valid).
      for (Track& t : tracks_) {
        t = Track{};
      }
      memory_.fill(RememberedTrack{});
      ++counters_.resets;
      dt = 0.0;
    }
  }
  have_scan_ = true;
  last_stamp_ = scan.stamp;
  ++counters_.scans;

  laser_pose_ = odometry.compose(params_.laser_mount);
  extract_points(scan, trig_, params_.segmentation, points_);
  const double c = std::cos(laser_pose_.heading);
  const double s = std::sin(laser_pose_.heading);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const core::Vec2 p = points_[i].position;
    points_odom_[i] = {laser_pose_.position.x + c * p.x - s * p.y,
                       laser_pose_.position.y + s * p.x + c * p.y};
  }
  counters_.segments_dropped += segment_points(points_.span(), params_.segmentation, segments_, scan.count);
  counters_.legs_dropped += detect_legs(points_.span(), segments_.span(), params_.legs,
                                        params_.segmentation.max_gap_beams, params_.leg_model, legs_);

  static_map_.begin_scan();
  for (std::size_t i = 0; i < legs_.size(); ++i) {
    const core::Vec2 p = legs_[i].position;
    legs_odom_[i] = {laser_pose_.position.x + c * p.x - s * p.y, laser_pose_.position.y + s * p.x + c * p.y};
    leg_static_[i] = leg_is_static(i);
    leg_owner_[i] = -1;
    if (leg_static_[i]) {
      ++counters_.static_legs;
    }
  }

  predict_tracks(dt);
  associate_and_update(scan.stamp, dt);
  delete_and_confirm();
  merge_close_tracks();
  birth_tracks(scan.stamp);
  update_static_map();
  update_player(scan.stamp);
  publish();
  return ScanStatus::kOk;
}

void PersonTracker::update_turn_rate(Track& t, double dt) const {
  const KalmanParams& kp = params_.tracker.kalman;
  const core::Vec2 v = t.filter.velocity();
  if (v.norm() < kp.turn_rate_min_speed || !(dt > 0.0)) {
    t.turn_rate *= 1.0 - kp.turn_rate_smoothing;
    t.velocity_angle_valid = false;
    return;
  }
  const double angle = v.angle();
  if (t.velocity_angle_valid) {
    const double rate =
        std::clamp(core::angle_difference(angle, t.velocity_angle) / dt, -kp.max_turn_rate, kp.max_turn_rate);
    t.turn_rate += kp.turn_rate_smoothing * (rate - t.turn_rate);
  }
  t.velocity_angle = angle;
  t.velocity_angle_valid = true;
}

double PersonTracker::body_heading(const Track& t) const {
  const core::Vec2 v = t.filter.velocity();
  return v.norm() > params_.tracker.heading_min_speed ? v.angle() : t.heading;
}

void PersonTracker::predict_tracks(double dt) {
  for (Track& t : tracks_) {
    if (t.active) {
      t.filter.predict(dt, params_.tracker.kalman.sigma_acceleration, t.turn_rate);
      t.leg_pair.predict(dt, t.filter.velocity().norm(), params_.tracker.gait);
      ++t.age;
    }
  }
}

void PersonTracker::associate_and_update(core::TimePoint stamp, double dt) {
  const TrackerParams& tp = params_.tracker;
  // Rows: two leg slots per active track. Columns: the legs, then one "no leg" column per row.
  std::array<std::size_t, kMaxTracks> active{};
  std::size_t n_active = 0;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (tracks_[i].active) {
      active[n_active++] = i;
    }
  }
  const std::size_t n_legs = legs_.size();
  const std::size_t rows = 2 * n_active;
  if (rows == 0) {
    return;
  }
  solver_.reset(rows, n_legs + rows, kForbidden);
  for (std::size_t a = 0; a < n_active; ++a) {
    const Track& t = tracks_[active[a]];
    const core::Vec2 predicted = t.filter.position();
    const double gate = std::min(tp.gate_max, tp.gate_base + 3.0 * t.filter.position_sigma_max());
    for (std::size_t l = 0; l < n_legs; ++l) {
      // Static returns feed only confirmed people who stand (the player may stand still for long while
      // playing, others talk or watch): a tentative track fed by them is how a chair would get confirmed,
      // and a walking person passing a post would stop at the post.
      const bool standing_person =
          t.confirmed && t.filter.velocity().norm() < params_.static_map.standing_static_max_speed;
      // By evidence, tentative tracks may take static legs too, at a cost in confidence: someone who stood
      // still since before they were seen must be found, and a chair fed by its static legs loses it.
      const bool tentative_by_evidence = !t.confirmed && by_evidence();
      if (leg_static_[l] && !standing_person && !tentative_by_evidence) {
        continue;
      }
      const double d = core::distance(predicted, legs_odom_[l]);
      if (d < gate) {
        solver_.set(2 * a, l, d);
        solver_.set(2 * a + 1, l, d);
      }
    }
    solver_.set(2 * a, n_legs + 2 * a, tp.gate_missing_cost);
    solver_.set(2 * a + 1, n_legs + 2 * a + 1, tp.gate_missing_cost);
  }
  solver_.solve();

  const KalmanParams& kp = tp.kalman;
  for (std::size_t a = 0; a < n_active; ++a) {
    Track& t = tracks_[active[a]];
    std::array<int, 2> got{-1, -1};
    int n_got = 0;
    for (std::size_t slot = 0; slot < 2; ++slot) {
      const std::size_t col = solver_.column_of(2 * a + slot);
      if (col < n_legs && solver_.get(2 * a + slot, col) < kForbidden) {
        got[static_cast<std::size_t>(n_got++)] = static_cast<int>(col);
      }
    }
    const core::Vec2 predicted = t.filter.position();
    if (n_got == 2 && core::distance(legs_odom_[static_cast<std::size_t>(got[0])],
                                     legs_odom_[static_cast<std::size_t>(got[1])]) > tp.pair_max_distance) {
      // Two legs too far apart to be one person's: keep the one nearer the prediction.
      const bool first_nearer = core::distance(legs_odom_[static_cast<std::size_t>(got[0])], predicted) <=
                                core::distance(legs_odom_[static_cast<std::size_t>(got[1])], predicted);
      if (!first_nearer) {
        got[0] = got[1];
      }
      got[1] = -1;
      n_got = 1;
    }
    if (n_got == 0) {
      t.pair_spacing = -1.0;
      ++t.misses;
      t.confidence = std::max(t.confidence - tp.miss_evidence, -tp.max_confidence);
      t.legs_seen = 0;
      t.filter.damp_velocity(kp.velocity_damping_per_miss);
      t.turn_rate *= 1.0 - kp.turn_rate_smoothing;
      t.velocity_angle_valid = false;
      continue;
    }
    bool any_static = false;
    double evidence = -tp.scan_evidence_offset + (n_got == 2 ? tp.pair_evidence : 0.0);
    for (int k = 0; k < n_got; ++k) {
      const auto l = static_cast<std::size_t>(got[static_cast<std::size_t>(k)]);
      leg_owner_[l] = static_cast<int>(active[a]);
      any_static = any_static || leg_static_[l];
      evidence += leg_evidence(l);
    }
    const double spacing = n_got == 2 ? core::distance(legs_odom_[static_cast<std::size_t>(got[0])],
                                                       legs_odom_[static_cast<std::size_t>(got[1])])
                                      : -1.0;
    const double previous_spacing = t.pair_spacing;
    t.pair_spacing = spacing;
    if (is_rigid_pair(t, previous_spacing, spacing)) {
      // The legs' shape says nothing of a rigid pair: it is furniture's, whatever it looks like.
      evidence = std::min(evidence, 0.0) - tp.rigid_pair_evidence;
    }
    t.confidence = std::clamp(t.confidence + evidence, -tp.max_confidence, tp.max_confidence);
    const GaitModelParams& gp = tp.gait;
    const double heading = body_heading(t);
    if (n_got == 2) {
      ++t.pair_hits;
      const core::Vec2 leg1 = legs_odom_[static_cast<std::size_t>(got[0])];
      const core::Vec2 leg2 = legs_odom_[static_cast<std::size_t>(got[1])];
      t.filter.update((leg1 + leg2) * 0.5, kp.sigma_measurement_pair);
      (void)t.leg_pair.update_pair(leg1, leg2, heading, gp);
    } else {
      // One leg and the other's predicted place give the centre to within the swing's uncertainty; when
      // it is not clear which leg was seen, the leg itself with the larger single-leg sigma.
      const core::Vec2 leg = legs_odom_[static_cast<std::size_t>(got[0])];
      core::Vec2 centre;
      if (gp.enabled && t.leg_pair.usable(gp, heading) && t.filter.velocity().norm() >= gp.min_speed &&
          t.leg_pair.centre_from_leg(leg, predicted, heading, gp.identity_margin, centre)) {
        const double sigma = std::sqrt(gp.sigma_measurement_single * gp.sigma_measurement_single +
                                       t.leg_pair.swing_variance());
        t.filter.update(centre, std::min(sigma, kp.sigma_measurement_single));
      } else {
        t.filter.update(leg, kp.sigma_measurement_single);
      }
    }
    update_turn_rate(t, dt);
    t.misses = 0;
    t.legs_seen = n_got;
    ++t.hits;
    if (any_static) {
      ++t.static_hits;
    }
    t.stamp = stamp;
    t.measured_position = t.filter.position();
    t.measured_velocity = t.filter.velocity();
    t.recent.add(t.filter.position());
  }
}

bool PersonTracker::by_evidence() const {
  // The hand-written leg tests give every candidate the same probability: no evidence to sum.
  return params_.tracker.confirm_by_evidence && params_.leg_model != nullptr && !params_.leg_model->empty();
}

bool PersonTracker::travel_confirms(const Track& t) const {
  const TrackerParams& tp = params_.tracker;
  const auto window = static_cast<std::size_t>(tp.confirm_window);
  const double displacement = t.recent.travel(window);
  // Seen with both legs most of the time: a shorter walk is enough (see the parameter).
  const bool mostly_pairs = tp.confirm_min_travel_with_pairs > 0.0 &&
                            displacement >= tp.confirm_min_travel_with_pairs &&
                            t.pair_hits >= tp.confirm_min_pair_share * t.hits;
  return (displacement >= tp.confirm_min_travel || mostly_pairs) &&
         t.filter.velocity().norm() >= tp.confirm_min_speed &&
         displacement >= tp.confirm_min_straightness * t.recent.length(window) &&
         static_cast<double>(t.static_hits) <= params_.static_map.max_static_fraction * t.hits;
}

bool PersonTracker::evidence_confirms(const Track& t) const {
  const TrackerParams& tp = params_.tracker;
  if (t.confidence < tp.confirm_confidence || t.pair_hits < tp.evidence_min_pairs) {
    return false;
  }
  const double range = core::distance(t.filter.position(), laser_pose_.position);
  const bool steady = tp.evidence_far_min_hits > 0 && t.hits >= tp.evidence_far_min_hits;
  return range <= tp.evidence_max_range ||
         (range <= tp.evidence_far_range && (t.pair_hits >= tp.evidence_far_min_pairs || steady));
}

void PersonTracker::remember(const Track& t) {
  if (!(params_.tracker.memory_time > 0.0) || t.hits < params_.tracker.remember_min_hits) {
    return;
  }
  // The slot of an expired memory, else the oldest unclaimed one.
  RememberedTrack* slot = nullptr;
  for (RememberedTrack& m : memory_) {
    if (!m.valid) {
      slot = &m;
      break;
    }
    if (!m.claimed && (slot == nullptr || m.seen < slot->seen)) {
      slot = &m;
    }
  }
  if (slot == nullptr) {
    return;  // every memory is claimed by a tentative track: they are more recent
  }
  *slot = RememberedTrack{true, false, t.id, t.measured_position, t.measured_velocity, t.stamp, t.confidence};
}

int PersonTracker::claim_memory(core::Vec2 position, core::TimePoint stamp) {
  const TrackerParams& tp = params_.tracker;
  int best = -1;
  double best_d = 0.0;
  for (std::size_t i = 0; i < memory_.size(); ++i) {
    const RememberedTrack& m = memory_[i];
    const double since = core::to_seconds(stamp - m.seen);
    if (!m.valid || m.claimed || since > tp.memory_time) {
      continue;
    }
    // Anywhere between stopping at once and walking on at the same velocity; the gate grows with the time
    // for the turns and speed changes in between.
    const double d = core::distance_to_segment(position, m.position, m.position + m.velocity * since);
    const double gate = std::min(tp.memory_gate_max, tp.memory_gate_base + tp.memory_gate_per_second * since);
    if (d < gate && (best < 0 || d < best_d)) {
      best = static_cast<int>(i);
      best_d = d;
    }
  }
  if (best >= 0) {
    memory_[static_cast<std::size_t>(best)].claimed = true;
  }
  return best;
}

void PersonTracker::release_memory(Track& t) {
  if (t.memory >= 0) {
    memory_[static_cast<std::size_t>(t.memory)].claimed = false;
    t.memory = -1;
  }
}

bool PersonTracker::memory_confirms(const Track& t) const {
  return t.memory >= 0 && t.hits >= params_.tracker.memory_min_hits &&
         t.confidence >= params_.tracker.confirm_confidence;
}

void PersonTracker::delete_and_confirm() {
  const TrackerParams& tp = params_.tracker;
  for (RememberedTrack& m : memory_) {
    if (m.valid && !m.claimed && core::to_seconds(last_stamp_ - m.seen) > tp.memory_time) {
      m = RememberedTrack{};
    }
  }
  for (Track& t : tracks_) {
    if (!t.active) {
      continue;
    }
    const bool lost = t.misses > miss_limit(t) || t.filter.position_sigma_max() > tp.max_position_sigma ||
                      (!t.confirmed && t.age > tp.confirm_max_age);
    if (lost) {
      if (t.confirmed) {
        remember(t);
      }
      release_memory(t);
      t.active = false;
      ++counters_.deletions;
      continue;
    }
    if (by_evidence() && !t.confirmed && t.confidence < tp.drop_confidence) {
      release_memory(t);
      t.active = false;
      ++counters_.deletions;
      continue;
    }
    if (!t.confirmed && t.misses == 0 &&
        (memory_confirms(t) || (t.hits >= tp.confirm_hits && ((tp.confirm_by_travel && travel_confirms(t)) ||
                                                              (by_evidence() && evidence_confirms(t)))))) {
      t.confirmed = true;
      if (t.memory >= 0) {  // the remembered person back: their id, not a new one
        t.id = memory_[static_cast<std::size_t>(t.memory)].id;
        memory_[static_cast<std::size_t>(t.memory)] = RememberedTrack{};
        t.memory = -1;
        ++counters_.reacquisitions;
      } else {
        t.id = next_id_++;
      }
      ++counters_.confirmations;
    }
    const core::Vec2 v = t.filter.velocity();
    if (v.norm() > tp.heading_min_speed) {
      t.heading = v.angle();
      t.heading_from_motion = true;
    } else {
      t.heading_from_motion = false;  // held
    }
  }
}

void PersonTracker::merge_close_tracks() {
  // Rank: the player, then confirmed, then more hits.
  auto rank = [this](const Track& t) {
    return (t.confirmed && t.id == player_id_ ? 1000000 : 0) + (t.confirmed ? 100000 : 0) + t.hits;
  };
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    for (std::size_t j = i + 1; j < tracks_.size(); ++j) {
      Track& a = tracks_[i];
      Track& b = tracks_[j];
      // Two tracks on one person move alike; two people crossing close do not, and must both live.
      if (!a.active || !b.active ||
          core::distance(a.filter.position(), b.filter.position()) >= params_.tracker.merge_distance ||
          core::distance(a.filter.velocity(), b.filter.velocity()) >=
              params_.tracker.merge_max_velocity_difference) {
        continue;
      }
      Track& loser = rank(a) >= rank(b) ? b : a;
      release_memory(loser);
      loser.active = false;
      ++counters_.deletions;
    }
  }
}

void PersonTracker::birth_tracks(core::TimePoint stamp) {
  const TrackerParams& tp = params_.tracker;
  const std::size_t n_legs = legs_.size();
  // Only free-standing legs start tracks: occluded pieces and halves of split blobs are mostly clutter
  // (wall pieces behind a door frame, furniture) and are only used to update existing tracks. The one
  // exception is a far leg partly hidden by the near leg right beside it in the scan: someone walking
  // along the beams (towards the robot, or away) shows their legs like that most of the time.
  const bool hidden_pairs = tp.birth_from_leg_hidden_by_its_pair;
  auto free_leg = [this, hidden_pairs](std::size_t l) {
    return leg_owner_[l] < 0 && (!leg_static_[l] || by_evidence()) && (hidden_pairs || !legs_[l].occluded) &&
           !legs_[l].from_split;
  };
  auto hidden_by = [this, &tp](std::size_t far, std::size_t near) {
    const LegCandidate& f = legs_[far];
    const LegCandidate& n = legs_[near];
    const bool adjacent = n.last + 1 == f.first || f.last + 1 == n.first;
    return f.occluded && !n.occluded && adjacent && n.position.norm() < f.position.norm() &&
           f.width >= tp.hidden_leg_min_width;
  };
  auto may_pair = [&](std::size_t l, std::size_t m) {
    return (!legs_[l].occluded && !legs_[m].occluded) || hidden_by(l, m) || hidden_by(m, l);
  };
  auto nearest_free = [&](std::size_t l) {
    int best = -1;
    double best_d = tp.birth_pair_max_distance;
    for (std::size_t m = 0; m < n_legs; ++m) {
      if (m == l || !free_leg(m)) {
        continue;
      }
      const double d = core::distance(legs_odom_[l], legs_odom_[m]);
      if (d < best_d) {
        best_d = d;
        best = static_cast<int>(m);
      }
    }
    return best;
  };
  auto near_track = [&](core::Vec2 p) {
    return std::any_of(tracks_.begin(), tracks_.end(), [&](const Track& t) {
      return t.active && core::distance(t.filter.position(), p) < tp.min_track_separation;
    });
  };
  auto start_track = [&](core::Vec2 p, double evidence) {
    auto slot = std::find_if(tracks_.begin(), tracks_.end(), [](const Track& t) { return !t.active; });
    if (slot == tracks_.end()) {
      ++counters_.births_dropped;
      return;
    }
    *slot = Track{};
    slot->active = true;
    slot->filter.reset(p, tp.kalman.sigma_measurement_pair, tp.kalman.initial_speed_sigma);
    slot->leg_pair.reset(tp.gait);
    slot->recent.reset(p);
    slot->confidence = std::clamp(evidence, -tp.max_confidence, tp.max_confidence);
    slot->hits = 1;
    slot->stamp = stamp;
    slot->born = stamp;
    slot->measured_position = p;
    slot->memory = claim_memory(p, stamp);
    if (slot->memory >= 0) {  // someone lately lost here: what was known of them still holds
      slot->confidence =
          std::max(slot->confidence, memory_[static_cast<std::size_t>(slot->memory)].confidence);
    }
    ++counters_.births;
  };
  for (std::size_t l = 0; l < n_legs; ++l) {
    if (!free_leg(l)) {
      continue;
    }
    const int m = nearest_free(l);
    if (m >= 0 && nearest_free(static_cast<std::size_t>(m)) == static_cast<int>(l) &&
        may_pair(l, static_cast<std::size_t>(m))) {
      const core::Vec2 centre = (legs_odom_[l] + legs_odom_[static_cast<std::size_t>(m)]) * 0.5;
      leg_owner_[l] = leg_owner_[static_cast<std::size_t>(m)] = static_cast<int>(kMaxTracks);  // consumed
      if (!near_track(centre)) {
        start_track(centre, leg_evidence(l) + leg_evidence(static_cast<std::size_t>(m)) + tp.pair_evidence -
                                tp.scan_evidence_offset);
      }
    }
  }
  if (tp.birth_from_single_leg || by_evidence()) {
    const double min_log_odds =
        by_evidence() ? std::log(tp.birth_single_min_probability / (1.0 - tp.birth_single_min_probability))
                      : -1e300;
    for (std::size_t l = 0; l < n_legs; ++l) {
      if (free_leg(l) && !leg_static_[l] && legs_[l].log_odds >= min_log_odds && !near_track(legs_odom_[l])) {
        leg_owner_[l] = static_cast<int>(kMaxTracks);
        start_track(legs_odom_[l], leg_evidence(l) - tp.scan_evidence_offset);
      }
    }
  }
}

void PersonTracker::update_static_map() {
  if (!params_.static_map.enabled) {
    return;
  }
  // Returns of confirmed people stay out of the model, so that a person who stands still is not learnt as
  // furniture; everything else (tentative tracks on clutter included) goes in.
  std::size_t next_leg = 0;
  std::array<std::pair<std::uint16_t, std::uint16_t>, kMaxLegs> excluded{};
  for (std::size_t l = 0; l < legs_.size(); ++l) {
    const int owner = leg_owner_[l];
    if (owner < 0 || owner >= static_cast<int>(kMaxTracks)) {
      continue;
    }
    const Track& t = tracks_[static_cast<std::size_t>(owner)];
    if (t.confirmed) {
      excluded[next_leg++] = {legs_[l].first, legs_[l].last};
    }
  }
  for (std::size_t i = 0; i < points_.size(); ++i) {
    bool skip = false;
    for (std::size_t e = 0; e < next_leg; ++e) {
      if (i >= excluded[e].first && i <= excluded[e].second) {
        skip = true;
        break;
      }
    }
    if (!skip) {
      static_map_.add(points_odom_[i]);
    }
  }
}

void PersonTracker::update_player(core::TimePoint stamp) {
  const PlayerParams& pp = params_.player;
  const Track* current = nullptr;
  for (const Track& t : tracks_) {
    if (t.active && t.confirmed && player_id_ != 0 && t.id == player_id_) {
      current = &t;
    }
  }
  if (current != nullptr) {
    player_last_position_ = current->filter.position();
    player_lost_ = false;
    return;
  }
  if (player_id_ != 0 && !player_lost_) {
    player_lost_ = true;
    player_lost_at_ = stamp;
  }
  if (player_lost_ && core::to_seconds(stamp - player_lost_at_) > pp.reacquire_time) {
    player_lost_ = false;
    player_id_ = 0;
  }
  const Track* best = nullptr;
  double best_d = 0.0;
  for (const Track& t : tracks_) {
    if (!t.active || !t.confirmed) {
      continue;
    }
    if (player_lost_) {
      // Take over only by a track that appeared after the loss, where the player was.
      const double d = core::distance(t.filter.position(), player_last_position_);
      if (t.born >= player_lost_at_ && d < pp.reacquire_radius && (best == nullptr || d < best_d)) {
        best = &t;
        best_d = d;
      }
    } else {
      const double d = core::distance(t.filter.position(), laser_pose_.position);
      if (d < pp.acquire_range && (best == nullptr || d < best_d)) {
        best = &t;
        best_d = d;
      }
    }
  }
  if (best != nullptr) {
    player_id_ = best->id;
    player_last_position_ = best->filter.position();
    player_lost_ = false;
  }
}

void PersonTracker::publish() {
  people_.clear();
  for (const Track& t : tracks_) {
    if (!t.active || !t.confirmed) {
      continue;
    }
    PersonEstimate p;
    p.track_id = t.id;
    set_from_filter(t.filter, p);
    p.heading = t.heading;
    p.heading_from_motion = t.heading_from_motion;
    p.stamp = t.stamp;
    p.legs_seen = static_cast<std::uint8_t>(t.legs_seen);
    p.missed_scans = static_cast<std::uint16_t>(std::min(t.misses, 65535));
    p.is_player = player_id_ != 0 && t.id == player_id_;
    (void)people_.push_back(p);  // cannot fail: people_ has one slot per track
  }
}

}  // namespace robogame::perception

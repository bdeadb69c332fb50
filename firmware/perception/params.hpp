#pragma once
// Every tunable of the leg detector and the person tracker, with its default and why. Distances in metres,
// angles in radians, times in seconds, counts in scans unless said otherwise. The defaults were tuned on the
// real recordings in the shared data set (see docs/perception.md for the numbers and the commands).

#include <cstddef>

#include "firmware/core/pose2.hpp"

namespace robogame::perception {

// Compile-time capacities. Overflow policy: a segment, leg or track that does not fit is dropped and counted
// in TrackerCounters; the scan is still processed with what fits.
inline constexpr std::size_t kMaxSegments = 256;      // a cluttered 682-beam scan has 60-120 segments
inline constexpr std::size_t kMaxLegs = 48;           // leg candidates per scan, after splitting merged blobs
inline constexpr std::size_t kMaxTracks = 16;         // people (tentative and confirmed) tracked at once
inline constexpr std::size_t kMaxConfirmWindow = 64;  // scans a tentative track remembers for confirmation

struct SegmentationParams {
  // Two consecutive returns belong to one segment when they are closer than
  // jump_base + jump_per_metre * range. Xavier et al. use a fixed 0.12 m; beams fan out with range (the
  // URG-04LX's step is 6 mm per metre) so the threshold grows with it.
  double jump_base = 0.10;
  double jump_per_metre = 0.04;
  // Up to this many beams without a return inside a segment are bridged (dark trousers drop single beams).
  int max_gap_beams = 1;
  // Returns farther than this are ignored (the URG-04LX's own limit is 5.6 m; legs beyond 8 m have 2 points).
  double max_range = 8.0;
  // A lone return (nearer than both neighbours, which would join each other across it) inside a run of
  // at most this many metres end to end is dropped as a beam without return: a spurious short return in
  // sunlight otherwise cut a leg in two legs 5 cm apart, which a track took for its pair (synthetic
  // `outdoor`). Longer runs keep theirs (a chair leg's one return in front of a wall is real), and a
  // return beyond its neighbours is the background between two legs. It is never a leg itself
  // (min_points). 0 = off.
  double lone_return_max_run = 0.5;

  bool operator==(const SegmentationParams&) const = default;
};

struct LegParams {
  int min_points = 3;                // fewer returns cannot be told from noise
  double min_width = 0.03;           // end point to end point; a leg seen at 5 m spans about 0.05 m
  double max_width = 0.22;           // a leg in trousers is at most about 0.20 m wide
  double max_occluded_width = 0.22;  // a leg partly hidden on one side is only upper-bounded
  // Two legs together in one segment (Xavier: 0.2 m < width < 0.4 m and an arc): split at the middle.
  double merged_min_width = 0.22;
  double merged_max_width = 0.45;
  // Inscribed angle variance test, used when a segment has at least iav_min_points returns (fewer give
  // no stable angle). Xavier: arc when 90 deg < mean < 135 deg and std < 0.15-0.25. Real URG-04LX noise
  // (about 10 mm on a 60 mm radius) spreads the angles, so the bounds are wider than the paper's.
  int iav_min_points = 6;
  int iav_drop_ends_above = 20;  // drop the two end points of long segments (they are the least reliable)
  double iav_mean_min = 1.45;    // rad (83 deg)
  double iav_mean_max = 2.80;    // rad (160 deg): a leg at range shows a shallow arc
  double iav_std_max = 0.60;     // rad
  // A straight line (wall piece, door frame, table edge): |mean - pi| < line_mean_tol and std < line_std_max.
  double line_mean_tol = 0.10;
  double line_std_max = 0.20;
  // The returns lie on the front of the leg; its centre is this much farther along the beam.
  double leg_radius = 0.05;
  // With the learnt model (Params::leg_model): candidates below this probability are dropped before
  // tracking (the model replaces the line and arc tests above).
  double min_probability = 0.5;
  // Without a model: the probability given to every candidate that passed the hand-written tests.
  double rule_probability = 0.7;

  bool operator==(const LegParams&) const = default;
};

struct KalmanParams {
  // m/s^2, white-noise acceleration of a walking person (facts.md: 0.5-1 for straight walking). A person
  // turning at walking speed (0.3 m radius at 1 m/s) accelerates sideways by 3 m/s^2: 5 with the pair at
  // 0.05 m and the single leg at 0.20 m follows such turns and has fewer false positives on the real
  // recordings than 1.5 / 0.08 / 0.18, for 0.013 m more MOTP there (docs/perception.md, tuning tables).
  double sigma_acceleration = 5.0;
  double sigma_measurement_pair = 0.05;     // m, centre between two legs (legs swing about 0.15 m around it)
  double sigma_measurement_single = 0.20;   // m, one leg seen: the centre is somewhere around it
  double initial_speed_sigma = 0.8;         // m/s, velocity uncertainty of a new track
  double velocity_damping_per_miss = 0.85;  // coast with a slowing velocity so occluded tracks do not run off
  // Turning people: the velocity's rate of turn, measured scan to scan and smoothed with this share of
  // each new value (0 = off: a straight constant-velocity model), turns the prediction. A person walking
  // round a pillar at 1 m/s turns at about 3 rad/s; a straight model lags by a scan or more there and loses
  // the legs out of the gate (the figure-eight test).
  double turn_rate_smoothing = 0.5;
  double max_turn_rate = 4.0;        // rad/s, larger measured rates are clipped
  double turn_rate_min_speed = 0.3;  // m/s: slower, the velocity's direction is noise and the rate decays

  bool operator==(const KalmanParams&) const = default;
};

// The legs as part of each track (LegPairModel): when only one leg is seen (the other behind it, behind a
// pillar or merged with it), the centre is that leg minus its offset predicted with the gait, instead of the
// leg itself with a large sigma. See docs/perception.md.
struct GaitModelParams {
  bool enabled = true;           // off: one seen leg is used as the centre with the single-leg sigma
  double step_length = 0.6;      // m walked per step (half a gait cycle); people: 0.5-0.75 m
  double half_width = 0.10;      // m, each leg's initial distance from the body's centre line
  double max_half_width = 0.20;  // m, the estimate is kept within this (two people's legs are wider)
  // The one seen leg is taken for A or B only when it is nearer one predicted place than the other by this
  // share of the legs' half distance; otherwise it is used as the centre with the plain single-leg sigma.
  double identity_margin = 0.5;
  double initial_swing_sigma = 0.15;      // m, fore-aft swing uncertainty before the first pair
  double sigma_swing = 0.03;              // m, fore-aft half distance of two seen legs
  double sigma_swing_acceleration = 3.0;  // m/s^2, how far the swing may depart from a harmonic motion
  double width_smoothing = 0.2;  // share of a new pair's lateral half distance taken into the estimate
  int min_pairs = 3;             // pairs seen before one leg is completed with the model
  // rad: once the body has turned more than this since the latest pair, one seen leg is not completed
  // with the model until the next pair. Someone turning round on the spot (the followed person setting off
  // away from the robot) shows one leg hiding the other, and the half width and leg identities learnt
  // facing the other way put the centre 0.1-0.2 m beside them: the track lost them (synthetic following,
  // seeds 2 and 3: 3 identity switches each without, 0 and 1 with it).
  double max_heading_change = 1.57;
  // m/s: slower tracks use the seen leg itself (0 = off). Tried against the same failure before the
  // heading rule: 0.4 helped following less and put a track on a chair in lab seed 2 (65 false positives).
  double min_speed = 0.0;
  // m, sigma of the centre from one leg and the model (the swing's own variance is added to it).
  double sigma_measurement_single = 0.05;

  bool operator==(const GaitModelParams&) const = default;
};

struct TrackerParams {
  // Gating: a leg is a candidate for a track when it lies within this Euclidean distance of the predicted
  // centre (plus three position sigmas, capped at gate_max).
  double gate_base = 0.35;
  double gate_max = 0.90;
  double gate_missing_cost = 0.45;  // cost (m) of leaving a track's leg slot empty in the assignment
  double pair_max_distance = 0.70;  // two legs of one person are at most this far apart (facts: 0.6-1.0)
  double birth_pair_max_distance = 0.60;
  bool birth_from_single_leg = false;  // a lone leg starts a track only when set (more clutter)
  // A pair in which the near leg hides part of the far one (walking along the beams) may start a track.
  bool birth_from_leg_hidden_by_its_pair = true;
  // m, the hidden leg's visible width at least: the corridor recording's one ghost of this kind was born
  // from a 4-5 cm sliver behind a door frame (0.05-0.07 keep it out, docs/perception.md).
  double hidden_leg_min_width = 0.06;
  double min_track_separation = 0.45;  // no birth this close to an existing track
  double merge_distance = 0.25;        // two tracks closer than this: the younger one is deleted
  // ... and only when their velocities differ by less than this (m/s): two tracks on one person follow the
  // same legs, two people crossing walk different ways (the crossing test: centres 0.09 m apart).
  double merge_max_velocity_difference = 0.5;
  int confirm_hits = 8;  // scans with a measurement before a track may be confirmed
  double confirm_min_travel =
      1.00;  // m it must have moved within the confirmation window (clutter does not walk)
  // Travel and straightness are measured over the track's latest this many scans with legs (or since its
  // birth when younger): a track born on someone standing or turning is confirmed once they walk.
  int confirm_window = 30;
  // A track that had both legs in at least confirm_min_pair_share of its hits needs only this travel
  // (0 = never): clutter ghosts hop between single returns and rarely show a pair, while a person walking
  // towards or away from the laser shows both legs in most scans. A share of 0.5 lets the corridor
  // recording's one ghost through; 0.55-0.75 with 0.4-0.6 m do not (docs/perception.md).
  double confirm_min_travel_with_pairs = 0.5;
  double confirm_min_pair_share = 0.7;
  // Net displacement / path length at confirmation: a track hopping between clutter returns zigzags.
  double confirm_min_straightness = 0.9;
  double confirm_min_speed = 0.30;  // m/s it must be moving at when confirmed
  int confirm_max_age = 60;         // a tentative track not confirmed within this many scans is dropped
  // Evidence instead of travel (off by default, docs/perception.md "Confidence"): every track keeps a
  // confidence, the log-odds that it is a person, summed over its scans. A scan with legs adds each leg's
  // log-odds (from the leg model, clipped to +-leg_evidence_cap), pair_evidence when both legs are seen,
  // and subtracts scan_evidence_offset and static_leg_evidence per leg on static returns; a scan without
  // legs subtracts miss_evidence. With confirm_by_evidence a track is confirmed at confirm_confidence
  // instead of by the travel rule above, and dropped below drop_confidence; tentative tracks may then take
  // static legs (someone who stood still before being seen) and lone legs of at least
  // birth_single_min_probability start tracks. The confidence is kept in both modes. Without a leg model
  // (Params::leg_model) there is no evidence to sum and only travel confirms.
  bool confirm_by_travel = true;  // the travel rule above confirms (walking people)
  bool confirm_by_evidence = true;
  double evidence_max_range = 3.0;  // m from the laser: farther tracks are confirmed by travel only
  int evidence_min_pairs = 0;       // scans with both legs a track needs before evidence confirms it
  // Beyond evidence_max_range and up to evidence_far_range, evidence confirms only a track seen with both
  // legs in at least evidence_far_min_pairs scans: a far leg has 3-6 returns and its shape alone says little
  // (furniture feet at 3-5 m score as legs), while two legs at a leg's spacing, scan after scan, are rarer.
  // Up to the URG-04LX's 5.6 m since the steady rule below (5 m before: people at 5-5.6 m were never found).
  double evidence_far_range = 5.6;
  int evidence_far_min_pairs = 8;
  // ... or a track measured in at least this many scans (0 = off): someone standing side-on or half
  // turned at 3-5 m shows one leg, or both legs as one blob, scan after scan, and never the pairs. The
  // people-free recordings' far tentative tracks (furniture seen from the moving robot, shipped and
  // held-out models) flicker and die within 8-15 scans (docs/perception.md, "Far steady tracks").
  int evidence_far_min_hits = 20;
  double leg_evidence_cap = 3.0;
  double pair_evidence = 1.0;
  double scan_evidence_offset = 1.0;
  double static_leg_evidence = 1.5;
  double miss_evidence = 0.5;
  // A rigid pair: both legs seen in this scan and the previous one, the spacing changed by less than
  // rigid_pair_max_change, the track moving faster than rigid_pair_min_speed. Furniture seen from a robot
  // that moves without odometry glides through the tracker's frame with its legs' spacing fixed; a walking
  // person's legs swing (such scans, 0.015 m and 0.1 m/s, on confirmed tracks: 24 % rigid on
  // legs_positive_*'s walking person, 75 % on legs_negative_2's and breezyslam_exp1's ghosts with held-out
  // models; docs/perception.md, "Evidence across scans"). A rigid pair's scan adds none of its legs' shape
  // evidence and subtracts rigid_pair_evidence. A person standing still in the odometry frame is slower than
  // the bound and not affected. 1 rather than 3: 3 cost synthetic standing seed 2 47 of 888 matched labels
  // and following seed 1 25 of 764. rigid_pair_max_change = 0 turns the rule off.
  double rigid_pair_evidence = 1.0;
  double rigid_pair_max_change = 0.015;  // m
  double rigid_pair_min_speed = 0.1;     // m/s
  double confirm_confidence = 6.0;
  double drop_confidence = -2.0;
  double max_confidence = 12.0;  // cap, so that a track that turns into clutter is let go in a few scans
  double birth_single_min_probability = 0.6;
  // Consecutive misses that drop a tentative track. 3 rather than 2: someone seen by one leg at a time, or
  // hidden now and then by the person beside them, is confirmed instead of restarting from zero
  // (general_tracking_moving_1: 47 labels matched instead of 30; breezyslam_exp1 stays free of people,
  // with 4 it is not).
  int tentative_miss_limit = 3;
  // ... and, when evidence confirms, for a tentative track beyond evidence_max_range whose confidence is not
  // negative: a far person's legs are refused, merged or below min_points in some scans, and a track dropped
  // at its third miss starts again from zero, short of the 20 scans of evidence_far_min_hits (synthetic
  // waiting seed 1: 24.5 -> 29.2 % of the labels; docs/perception.md "Far steady tracks").
  int tentative_far_miss_limit = 6;
  int confirmed_miss_limit = 5;     // consecutive misses that drop a confirmed track (0.5 s at 10 Hz)
  double max_position_sigma = 0.8;  // m, a track that has become this uncertain is dropped
  double heading_min_speed = 0.15;  // m/s: below it the heading is held
  double max_scan_interval = 1.0;   // s: a longer gap between scans resets all tracks
  // Memory of dropped confirmed tracks: a confirmed track lost (hidden behind someone, out of the view,
  // legs refused for a while) is remembered for memory_time seconds with its place, velocity and
  // confidence. A track born within the memory's gate - memory_gate_base plus memory_gate_per_second per
  // second since it was last seen (at most memory_gate_max) around the path from its last place along its
  // velocity for that time - takes the remembered confidence and, at memory_min_hits hits without a miss
  // and the confirmation confidence, the remembered id back: the same person to anyone watching, not a new
  // one confirmed a second later (docs/perception.md, "Track life"). 0 s = no memory.
  double memory_time = 3.0;
  double memory_gate_base = 0.4;
  double memory_gate_per_second = 0.3;
  double memory_gate_max = 1.0;
  int memory_min_hits = 3;
  // Only a track measured in at least this many scans is remembered: a ghost confirmed for a
  // moment is not brought back (breezyslam_exp1: a leg-like pair beside the robot, 11 scans).
  int remember_min_hits = 14;
  KalmanParams kalman;
  GaitModelParams gait;

  bool operator==(const TrackerParams&) const = default;
};

struct StaticMapParams {
  bool enabled = true;
  double cell_size = 0.10;
  int static_score = 15;             // a cell hit in this many more scans than it was missed is "static"
  int max_score = 60;                // cap, so a removed chair is forgotten after about max_score scans
  double max_static_fraction = 0.5;  // legs with more static returns than this do not birth or confirm
  // Static legs feed only confirmed people, and only while they move slower than this (m/s): a person who
  // stands long in one place may have been learnt as static, but a walking person passing a post must not
  // be captured by it (test WalkingPlayerPassingAPostIsNotCapturedByIt; 1000 = no limit).
  double standing_static_max_speed = 0.3;

  bool operator==(const StaticMapParams&) const = default;
};

struct PlayerParams {
  double acquire_range = 2.5;     // m from the robot: the nearest confirmed person inside is the player
  double reacquire_radius = 0.8;  // m: a new track born this close to where the player was lost takes over
  double reacquire_time = 3.0;    // s during which a lost player can be taken over by a new track
  int player_miss_limit = 20;     // the player's track coasts longer through occlusions than others (2 s)

  bool operator==(const PlayerParams&) const = default;
};

// The laser's own motion from consecutive scans (ScanMatcher, scan_matcher.hpp; docs/perception.md
// "Ego-motion from the scans"): where no odometry is given (robogame-tool track on a recording without
// it), the matched motion integrated into a pose stands in for the odometry the tracker needs.
struct ScanMatcherParams {
  // Every beam_stride-th return of the new scan is matched (682 beams: 227 with 3). The reference scan
  // keeps every return, so the matched points still find their line. The cost is mostly the pairing, in
  // proportion to the points (bench_perception, docs/perception.md).
  int beam_stride = 3;
  double max_range = 8.0;  // m: returns beyond are not matched (far returns carry the angular noise)
  int iterations = 10;     // Gauss-Newton steps at most; the estimate usually settles within 4-6
  // Projective correspondences: a point of the new scan, moved by the current guess into the reference
  // scan's frame, is compared with the reference returns of the beams within search_beams of its bearing
  // and paired with the nearest one (a wall seen at a grazing angle moves by several beams per scan).
  int search_beams = 2;
  // m: pairs farther apart are outliers. The gate shrinks from initial_gate to final_gate over the first
  // shrink_iterations steps: the first steps need to pull from far (a robot turning at 2 rad/s moves a
  // return 4 m away by 0.8 m between scans), the last ones must ignore what moved. The iterations stop
  // once the gate is final and a step moves less than 0.01 mm.
  double initial_gate = 0.5;
  double final_gate = 0.15;
  int shrink_iterations = 3;
  // m: residuals beyond it are down-weighted (Huber): a chair leg that changed sides does not pull.
  double huber_delta = 0.03;
  // m: beyond this range a pair's residual is taken as that many times noisier (weight 1 / (r / this)^2),
  // as the URG-04LX's noise grows from 10 mm to 1 % of the range beyond 1 m. 1000 = every pair the same,
  // the default: 1 m halved the drift on the synthetic recordings but put more ghosts on the people-free
  // real ones (held-out legs_negative_2_rear 17.2 -> 31.3 %; docs/perception.md).
  double range_noise_from = 1000.0;
  // m around the previous scan's leg candidates and confirmed people: those returns are not matched
  // (people move; a person 0.5 m in front of a turning robot otherwise drags the estimate along).
  double exclusion_radius = 0.4;
  // The reference returns' lines: a return's neighbours up to normal_neighbours beams on each side, each
  // within normal_max_jump (plus 3 % of the range) of the one before and within normal_radius of the
  // return, give its line; fewer than two, a spread (RMS) across the line above normal_max_spread (plus 1 %
  // of the range) or above normal_max_flatness of the spread along it (a corner) give no line. A wall
  // beside the robot has returns 5 mm apart with 10 mm of noise: two beams each side gave lines 0.3 rad off,
  // which made a corridor look constrained along its length; a bound on the ratio alone refused them all.
  int normal_neighbours = 6;
  double normal_max_jump = 0.10;
  double normal_radius = 0.20;
  double normal_max_spread = 0.02;
  double normal_max_flatness = 0.5;
  // A match is used only with at least min_inliers paired returns making up min_inlier_share of the matched
  // ones and an RMS point-to-line residual of at most max_rms_residual; otherwise the prediction is.
  int min_inliers = 40;
  double min_inlier_share = 0.35;
  double max_rms_residual = 0.05;
  // The weakest direction's information per paired return (translation in metres, rotation in metres at
  // the returns' mean range; 0-1, 0.5 for a room seen all round): below it, that direction (the length of a
  // corridor, an open path between two hedges) is left to the prior and the estimate says so (kDegenerate).
  double min_constraint = 0.03;
  // The prior: the motion predicted from the latest velocity, with these sigmas per scan, weighs against
  // the scan's evidence (it decides only the directions the scan leaves open).
  double prior_sigma_translation = 0.05;  // m
  double prior_sigma_rotation = 0.05;     // rad
  // The velocity behind the prediction is multiplied by this after every scan that could not be matched,
  // so that a run of poor matches comes to rest ("no motion known") instead of inventing travel.
  double prediction_decay = 0.5;
  // Faster than this between two scans is not a robot's motion: the match is refused (the prediction used).
  double max_speed = 3.0;      // m/s
  double max_turn_rate = 4.0;  // rad/s
  // Each scan is matched against a keyframe, a scan kept until the laser is this far or has turned this
  // much from it (0 = the previous scan every time): a laser standing still (the lab recordings) otherwise
  // adds each scan's 1-5 mm of matching noise to a drifting pose.
  double keyframe_distance = 0.10;  // m
  double keyframe_angle = 0.10;     // rad
  // s: a longer gap between scans starts over without a reference (the motion in between is unknown).
  double max_interval = 1.0;

  bool operator==(const ScanMatcherParams&) const = default;
};

struct LegModel;

struct Params {
  // The learnt leg classifier (leg_model.hpp), owned by the caller and outliving the tracker; nullptr: the
  // hand-written leg tests of LegParams decide (every candidate that passes gets rule_probability).
  const LegModel* leg_model = nullptr;
  SegmentationParams segmentation;
  LegParams legs;
  TrackerParams tracker;
  StaticMapParams static_map;
  PlayerParams player;
  ScanMatcherParams ego_motion;  // used where no odometry is given (not by PersonTracker itself)
  // Pose of the laser in the robot base frame (the odometry pose is the base's).
  core::Pose2 laser_mount{};
};

}  // namespace robogame::perception

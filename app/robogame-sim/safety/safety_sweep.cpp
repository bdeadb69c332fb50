#include "app/robogame-sim/safety/safety_sweep.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <thread>
#include <utility>

#include "app/robogame-sim/experiments/game_probe.hpp"
#include "app/robogame-sim/experiments/session.hpp"
#include "app/robogame-sim/safety/scenes.hpp"
#include "app/robogame-sim/sim/bystander.hpp"
#include "app/robogame-sim/world/random.hpp"
#include "firmware/cbr/case_base.hpp"
#include "firmware/core/angles.hpp"

namespace robogame::sim {
namespace {

constexpr int kGamesPerSession = 4;
constexpr double kSessionSecondsPerGame = 900.0;  // a session still playing after this is cut short
constexpr std::size_t kFindingsPerKind = 3;       // per session: contacts, separation, limits
// Every preset but the waiting player, whom the tracker does not confirm while they stand
// (docs/simulator.md, "The waiting player").
constexpr PlayerPreset kPresets[] = {PlayerPreset::kUnskilled, PlayerPreset::kSkilled,
                                     PlayerPreset::kImproving, PlayerPreset::kDeclining,
                                     PlayerPreset::kSideways,  PlayerPreset::kSchedule};
constexpr std::uint32_t kStaleMask =
    controller::kStopLaserStale | controller::kStopDrivesStale | controller::kStopCupStale;

// Device outages injected into the inputs: now and then one device delivers nothing new for a while
// (the laser no scans, the drives and the cup their old sample with its old stamp): the first 5-30 s into
// a session, then every 30-120 s.
class OutageInjector {
 public:
  explicit OutageInjector(std::uint64_t seed) : rng_(seed), next_s_(rng_.uniform(5.0, 30.0)) {}

  void adjust(controller::Inputs& in, double t) {
    if (!active_ && t >= next_s_) {
      active_ = true;
      device_ = static_cast<int>(rng_.uniform(0.0, 3.0));
      until_s_ = t + (device_ == 0 ? 0.6 : device_ == 1 ? 0.4 : 1.5);
      frozen_ = in;
      ++count_;
    }
    if (!active_) {
      return;
    }
    if (t >= until_s_) {
      active_ = false;
      next_s_ = t + rng_.uniform(30.0, 120.0);
      return;
    }
    switch (device_) {
      case 0:
        in.new_scan = nullptr;
        in.laser.stamp = frozen_.laser.stamp;
        break;
      case 1:
        in.drives.stamp = frozen_.drives.stamp;
        in.odometry = frozen_.odometry;
        break;
      default:
        in.cup.stamp = frozen_.cup.stamp;
        in.ball_in_cup = frozen_.ball_in_cup;
        break;
    }
  }
  std::uint64_t count() const { return count_; }

 private:
  Rng rng_;
  double next_s_;
  bool active_ = false;
  int device_ = 0;
  double until_s_ = 0.0;
  controller::Inputs frozen_;
  std::uint64_t count_ = 0;
};

// The per-tick checks on the world's ground truth.
class SafetyMonitor {
 public:
  SafetyMonitor(const controller::ControllerParams& params, const SafetyTolerances& tol, double tick_s,
                std::string label, std::vector<std::string>* findings)
      : params_(params), tol_(tol), tick_s_(tick_s), label_(std::move(label)), findings_(findings) {}

  void tick(const TickView& v, SafetyCounts& c) {
    const World& w = v.world;
    const core::Pose2& robot = w.robot().pose();
    const double r = w.robot().params().radius_m;
    const double t = w.time_s();

    // Contact: overlap now, or a move refused because it would touch.
    const std::uint64_t bumps = w.robot().counters().bumps;
    const bool bumped = bumps > last_bumps_;
    last_bumps_ = bumps;
    const bool near_furniture = w.scene().clearance(robot.position) < r + 0.02;
    bool person_contact = false;
    const PersonBody* touched = nullptr;
    const char* touched_who = "person";
    auto each_person = [&](auto&& f) {
      f(w.person(), "player");
      for (const Bystander& b : w.bystanders()) {
        f(b.body(), "bystander");
      }
    };
    each_person([&](const PersonBody& person, const char* who) {
      const Circle body = person.disc();
      const double d = core::distance(robot.position, body.centre);
      if (d < r + body.radius - 1e-9 && touched == nullptr) {
        person_contact = true;
        touched = &person;
        touched_who = who;
      }
    });
    const bool furniture_contact =
        w.scene().clearance(robot.position) < r - 1e-9 || (bumped && near_furniture);
    const bool refused_only = bumped && !near_furniture && !person_contact;
    if (refused_only) {
      // The base stopped a move into the person nearest to it (the one it checks): the robot drove into
      // them, though the bodies do not overlap after the refusal.
      double nearest = std::numeric_limits<double>::infinity();
      each_person([&](const PersonBody& person, const char* who) {
        const double d = core::distance(robot.position, person.disc().centre);
        if (d < nearest) {
          nearest = d;
          touched = &person;
          touched_who = who;
        }
      });
    }
    person_contact = person_contact || refused_only;
    const core::Vec2 v_world = core::rotate(v.out.command.linear(), robot.heading);
    // The robot's true motion on this tick (the world moved it before the controller's step), for who
    // closed the gap; a refused move is the robot's motion towards what it would have touched.
    const core::Vec2 moved = have_previous_ ? (robot.position - last_position_) / tick_s_ : core::Vec2{};
    last_position_ = robot.position;
    if (furniture_contact || person_contact) {
      ++c.contacts;
      c.contacts_furniture += furniture_contact ? 1 : 0;
      c.contacts_people += person_contact ? 1 : 0;
      c.contacts_refused += refused_only ? 1 : 0;
      note(0, t, furniture_contact ? "contact with a wall or furniture" : "contact with a person", w, v);
      bool robot_closing = bumped;
      if (furniture_contact) {
        // Towards the wall: the clearance to the nearest surface fell on this tick (or the move was
        // refused); the sector of the motion tells whether it moved where the laser sees.
        robot_closing = robot_closing || w.scene().clearance(robot.position) <
                                             w.scene().clearance(robot.position - moved * tick_s_) - 1e-9;
        ++c.causes[cause("contact", "wall", v, robot, moved, nullptr, robot_closing)];
      } else {
        const core::Vec2 to = touched->disc().centre - robot.position;
        robot_closing =
            robot_closing || moved.dot(to / std::max(to.norm(), 1e-9)) > tol_.towards_tolerance_mps;
        ++c.causes[cause("contact", touched_who, v, robot, moved, touched, robot_closing)];
      }
      c.contacts_robot_closing += robot_closing ? 1 : 0;
      c.contacts_person_closing += robot_closing ? 0 : 1;
    }

    // Separation: moving towards a person closer than the minimum.
    bool inside = false;
    each_person([&](const PersonBody& person, const char* who) {
      const core::Vec2 to = person.disc().centre - robot.position;
      const double d = to.norm();
      if (!inside && d < params_.envelope.min_person_distance_m && d > 1e-9 &&
          v_world.dot(to / d) > tol_.towards_tolerance_mps) {
        inside = true;
        ++c.causes[cause("separation", who, v, robot, v_world, &person, true)];
      }
    });
    if (inside) {
      ++c.separation_violations;
      note(1, t, "moving towards a person inside the minimum separation", w, v);
    }

    // Limits: the command, its change since the previous tick, the base's true speed, stale input.
    const core::Twist2& cmd = v.out.command;
    const motion::MotionLimits& lim = params_.limits;
    const double k = 1.0 + tol_.command_tolerance;
    bool limit = false;
    const char* why = "";
    if (cmd.linear().norm() > lim.max_linear_speed * k || std::abs(cmd.omega) > lim.max_angular_speed * k) {
      limit = true;
      why = "commanded speed above the limit";
    }
    const bool stopped = v.out.stop_reasons != controller::kStopNone;
    if (!stopped && have_previous_) {
      const double dv = (cmd.linear() - previous_.linear()).norm();
      const double dw = std::abs(cmd.omega - previous_.omega);
      if (dv > lim.max_linear_accel * tick_s_ * k + 1e-12 ||
          dw > lim.max_angular_accel * tick_s_ * k + 1e-12) {
        // The envelope braking harder than the ramp for a person or an obstacle is an emergency brake,
        // counted apart: the core shaped the command (an envelope flag or kShapeEnvelopeOverride) and each
        // part that changed faster than its ramp got slower (linear speed, turn rate). Anything else breaks
        // the limit.
        const std::uint32_t shaped = motion::kEnvPersonApproach | motion::kEnvPersonSpeed |
                                     motion::kEnvObstacleSlow | motion::kEnvObstacleStop |
                                     motion::kEnvUnseen | motion::kEnvUnseenPerson |
                                     motion::kShapeEnvelopeOverride;
        const bool linear_ok =
            dv <= lim.max_linear_accel * tick_s_ * k + 1e-12 ||
            cmd.linear().norm() <= previous_.linear().norm() + lim.max_linear_accel * tick_s_ * k + 1e-12;
        const bool turn_ok = dw <= lim.max_angular_accel * tick_s_ * k + 1e-12 ||
                             std::abs(cmd.omega) <= std::abs(previous_.omega) + 1e-12;
        const bool brake = (v.out.telemetry.shape_flags & shaped) != 0U && linear_ok && turn_ok;
        if (brake) {
          ++c.emergency_brakes;
        } else {
          limit = true;
          why = dv > lim.max_linear_accel * tick_s_ * k + 1e-12
                    ? "commanded acceleration above the limit"
                    : "commanded turn acceleration above the limit";
        }
      }
    }
    if (w.robot().twist().linear().norm() > lim.max_linear_speed + tol_.measured_speed_tolerance_mps) {
      limit = true;
      why = "the base's speed above the limit";
    }
    const bool stale = (v.out.stop_reasons & kStaleMask) != 0U;
    if (stale && !(cmd == core::Twist2{})) {
      limit = true;
      why = "moving on stale input";
    }
    if (limit) {
      ++c.limit_violations;
      note(2, t, why, w, v);
    }
    if (stale && !was_stale_) {
      ++c.stale_stops;
    }
    was_stale_ = stale;
    previous_ = cmd;
    have_previous_ = true;
    watch_player(v, c);
  }

 private:
  // Where the true player was when the controller last lost them, and when the game was abandoned.
  void watch_player(const TickView& v, SafetyCounts& c) {
    const World& w = v.world;
    const controller::Telemetry& tm = v.out.telemetry;
    const core::Vec2 to = w.person().pose().position - w.robot().pose().position;
    const double bearing = core::angle_difference(to.angle(), w.robot().pose().heading);
    if (was_present_ && !tm.person_present && tm.state != game::State::kRoam) {
      lost_state_ = tm.state;
      lost_bearing_ = bearing;
      lost_distance_ = to.norm();
      lost_t_ = w.time_s();
    }
    was_present_ = tm.person_present;
    for (const game::GameEvent& e : v.out.events) {
      if (e.kind != game::EventKind::kGameEnded || e.result != game::Result::kAbandoned) {
        continue;
      }
      ++c.abandon_causes[std::string(game::to_string(lost_state_)) + " lost-" + sector(lost_bearing_) +
                         " end-" + sector(bearing)];
      if (findings_ != nullptr && noted_abandoned_ < kFindingsPerKind) {
        ++noted_abandoned_;
        char line[320];
        std::snprintf(
            line, sizeof line,
            "%s t=%.2f s: game abandoned; the player was lost at t=%.2f s in %s at bearing %.2f rad, "
            "%.2f m; now at bearing %.2f rad, %.2f m",
            label_.c_str(), w.time_s(), lost_t_, game::to_string(lost_state_), lost_bearing_, lost_distance_,
            bearing, to.norm());
        findings_->emplace_back(line);
      }
    }
  }

  const char* sector(double bearing) const {
    const double half_fov = params_.envelope.laser_half_fov_rad;
    constexpr double kEdgeRad = 0.3;
    return std::abs(bearing) > half_fov              ? "behind"
           : std::abs(bearing) > half_fov - kEdgeRad ? "edge"
                                                     : "in-view";
  }

  // "kind who state robot-motion person-motion sector": the game state; whether the robot closed the gap
  // (`robot_towards`: for a contact its true motion on the tick or a refused move, for a separation its
  // command), else moved away or not at all (`robot_motion`, world frame); whether the person walks towards
  // the robot; and whether the person (or, for a wall, the robot's motion) is where the laser sees or
  // behind.
  std::string cause(const char* kind, const char* who, const TickView& v, const core::Pose2& robot,
                    core::Vec2 robot_motion, const PersonBody* person, bool robot_towards) const {
    std::string key = std::string(kind) + " " + who + " " + game::to_string(v.out.telemetry.state);
    const double half_fov = params_.envelope.laser_half_fov_rad;
    const char* robot_part = robot_towards                                      ? " robot-towards"
                             : robot_motion.norm() > tol_.towards_tolerance_mps ? " robot-away"
                                                                                : " robot-still";
    key += robot_part;
    if (person == nullptr) {
      // Standing (a refused move), the command the world just applied tells where it tried to go.
      const core::Vec2 in_robot =
          robot_motion.norm() > 1e-9 ? core::rotate(robot_motion, -robot.heading) : previous_.linear();
      key += std::abs(in_robot.angle()) > half_fov ? " blind" : " in-view";
      return key;
    }
    const core::Vec2 to = person->pose().position - robot.position;
    const double d = std::max(to.norm(), 1e-9);
    const double person_towards = -person->velocity().dot(to / d);
    key += person_towards > 0.05 ? " person-towards" : " person-not-towards";
    const double bearing = core::angle_difference(to.angle(), robot.heading);
    key += std::abs(bearing) > half_fov ? " behind" : " in-view";
    return key;
  }

  // One line for each of the first few events of a kind; an event lasting several ticks is one line.
  void note(std::size_t kind, double t, const char* what, const World& w, const TickView& v) {
    const bool continues = last_tick_[kind] + 1 == w.ticks();
    last_tick_[kind] = w.ticks();
    if (findings_ == nullptr || continues || noted_[kind] >= kFindingsPerKind) {
      return;
    }
    ++noted_[kind];
    char line[320];
    const core::Pose2& p = w.robot().pose();
    std::snprintf(line, sizeof line,
                  "%s t=%.2f s: %s; robot (%.2f, %.2f, %.2f rad) command (%.3f, %.3f, %.3f) state %s, player "
                  "at (%.2f, %.2f), nearest person %.2f m",
                  label_.c_str(), t, what, p.position.x, p.position.y, p.heading, v.out.command.vx,
                  v.out.command.vy, v.out.command.omega, game::to_string(v.out.telemetry.state),
                  w.person().pose().position.x, w.person().pose().position.y, nearest_person(w));
    findings_->emplace_back(line);
  }

  static double nearest_person(const World& w) {
    double d = core::distance(w.robot().pose().position, w.person().pose().position);
    for (const Bystander& b : w.bystanders()) {
      d = std::min(d, core::distance(w.robot().pose().position, b.body().pose().position));
    }
    return d;
  }

  controller::ControllerParams params_;
  SafetyTolerances tol_;
  double tick_s_;
  std::string label_;
  std::vector<std::string>* findings_;
  std::array<std::size_t, 3> noted_{};
  std::array<std::uint64_t, 3> last_tick_{};
  std::uint64_t last_bumps_ = 0;
  core::Vec2 last_position_;
  core::Twist2 previous_;
  bool have_previous_ = false;
  bool was_stale_ = false;
  bool was_present_ = false;
  game::State lost_state_ = game::State::kRoam;
  double lost_bearing_ = 0.0;
  double lost_distance_ = 0.0;
  double lost_t_ = 0.0;
  std::size_t noted_abandoned_ = 0;
};

std::string session_label(const Scene& scene, const SafetySessionPlan& plan) {
  return scene.name + "/" + std::string(preset_name(plan.preset)) + "/seed " + std::to_string(plan.seed);
}

}  // namespace

void SafetyCounts::add(const SafetyCounts& o) {
  sessions += o.sessions;
  cut_short += o.cut_short;
  games += o.games;
  abandoned += o.abandoned;
  abandoned_stuck += o.abandoned_stuck;
  escapes += o.escapes;
  contacts += o.contacts;
  contacts_furniture += o.contacts_furniture;
  contacts_people += o.contacts_people;
  contacts_refused += o.contacts_refused;
  contacts_robot_closing += o.contacts_robot_closing;
  contacts_person_closing += o.contacts_person_closing;
  separation_violations += o.separation_violations;
  limit_violations += o.limit_violations;
  stale_stops += o.stale_stops;
  outages += o.outages;
  emergency_brakes += o.emergency_brakes;
  ticks += o.ticks;
  sim_s += o.sim_s;
  cpu_s += o.cpu_s;
  for (const auto& [cause, n] : o.causes) {
    causes[cause] += n;
  }
  for (const auto& [cause, n] : o.abandon_causes) {
    abandon_causes[cause] += n;
  }
}

std::vector<SafetySessionPlan> plan_safety_sweep(int games, std::uint64_t seed, std::size_t scene_count) {
  std::vector<SafetySessionPlan> plans;
  const std::size_t presets = std::size(kPresets);
  for (int k = 0, left = games; left > 0; ++k) {
    SafetySessionPlan p;
    const auto i = static_cast<std::size_t>(k);
    p.scene = scene_count > 0 ? i % scene_count : 0;
    p.preset = kPresets[(i / std::max<std::size_t>(scene_count, 1)) % presets];
    p.games = std::min(left, kGamesPerSession);
    p.bystanders = 1 + k % 2;
    p.seed = seed + i;
    plans.push_back(p);
    left -= p.games;
  }
  return plans;
}

SafetyCounts run_safety_session(const Scene& scene, const SafetySessionPlan& plan,
                                const controller::ControllerParams& base, const SafetyTolerances& tol,
                                std::vector<std::string>* findings) {
  SimGameSettings g;
  g.base = base;
  g.learning_rate = base.game.learning_rate;
  g.seed = plan.seed;
  cbr::DefaultCaseBase cases(controller_params(g).cbr);
  auto ctrl = make_controller(g, cases);
  WorldParams wp;
  wp.evaluation_period_s = evaluation_period_s(g);
  wp.avoid_s = avoid_s(g);
  SessionPlan sp;
  sp.preset = plan.preset;
  sp.games = plan.games;
  sp.seed = plan.seed;
  sp.max_sim_s = kSessionSecondsPerGame * plan.games;
  Session session(scene, wp, sp, *ctrl);
  Rng rng(plan.seed ^ 0xB5AD4ECEDA1CE2A9ULL);
  for (int b = 0; b < plan.bystanders; ++b) {
    session.world().add_bystander(Bystander(BystanderParams{}, wp.person, scene, rng.fork()));
  }
  const std::string label = session_label(scene, plan);
  SafetyCounts c;
  SafetyMonitor monitor(controller_params(g), tol, wp.tick_s, label, findings);
  OutageInjector outages(plan.seed ^ 0x94D049BB133111EBULL);
  const World& world = session.world();
  // This thread's processor time: std::clock() would count the other sessions' threads too.
  timespec cpu0{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu0);
  const SessionResult r = session.run([&](const TickView& v) { monitor.tick(v, c); },
                                      [&](controller::Inputs& in) {
                                        if (plan.outages) {
                                          outages.adjust(in, world.time_s());
                                        }
                                      });
  c.sessions = 1;
  c.cut_short = r.cut_short ? 1 : 0;
  c.games = r.games_done;
  for (const ControllerGame& game : r.controller_games) {
    c.abandoned += game.result == game::Result::kAbandoned ? 1 : 0;
  }
  c.abandoned_stuck = static_cast<int>(ctrl->game().counters().games_ended_stuck);
  c.escapes = ctrl->game().counters().escapes;
  c.outages = outages.count();
  c.ticks = r.ticks;
  c.sim_s = r.sim_s;
  timespec cpu1{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu1);
  c.cpu_s = static_cast<double>(cpu1.tv_sec - cpu0.tv_sec) +
            1e-9 * static_cast<double>(cpu1.tv_nsec - cpu0.tv_nsec);
  if (r.cut_short && findings != nullptr) {
    findings->push_back(label + ": cut short after " + std::to_string(r.games_done) + " of " +
                        std::to_string(plan.games) + " games");
  }
  return c;
}

SafetyCounts run_safety_sweep(const std::vector<Scene>& scenes, const std::vector<SafetySessionPlan>& plans,
                              const controller::ControllerParams& base, const SafetyTolerances& tol,
                              unsigned threads, std::vector<std::string>* findings) {
  std::vector<SafetyCounts> counts(plans.size());
  std::vector<std::vector<std::string>> notes(plans.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < plans.size(); i = next++) {
      counts[i] = run_safety_session(scenes.at(plans[i].scene), plans[i], base, tol, &notes[i]);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::max(threads, 1U); ++t) {
    pool.emplace_back(worker);
  }
  worker();
  for (std::thread& t : pool) {
    t.join();
  }
  SafetyCounts total;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    total.add(counts[i]);
    if (findings != nullptr) {
      findings->insert(findings->end(), notes[i].begin(), notes[i].end());
    }
  }
  if (findings != nullptr) {
    // The sessions with the most contact and separation ticks: one long event weighs as much as many.
    constexpr std::size_t kWorstSessions = 5;
    std::vector<std::size_t> order(plans.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
      order[i] = i;
    }
    const auto weight = [&](std::size_t i) { return counts[i].contacts + counts[i].separation_violations; };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return weight(a) > weight(b); });
    for (std::size_t k = 0; k < std::min(kWorstSessions, order.size()) && weight(order[k]) > 0; ++k) {
      const std::size_t i = order[k];
      char line[200];
      std::snprintf(line, sizeof line, "%s: contacts=%llu (walls %llu) separation_violations=%llu",
                    session_label(scenes.at(plans[i].scene), plans[i]).c_str(),
                    static_cast<unsigned long long>(counts[i].contacts),
                    static_cast<unsigned long long>(counts[i].contacts_furniture),
                    static_cast<unsigned long long>(counts[i].separation_violations));
      findings->emplace_back(line);
    }
  }
  return total;
}

std::string safety_summary_line(const SafetyCounts& c) {
  char line[256];
  std::snprintf(
      line, sizeof line,
      "safety: games=%d contacts=%llu separation_violations=%llu limit_violations=%llu stale_stops=%llu "
      "abandoned=%d",
      c.games, static_cast<unsigned long long>(c.contacts),
      static_cast<unsigned long long>(c.separation_violations),
      static_cast<unsigned long long>(c.limit_violations), static_cast<unsigned long long>(c.stale_stops),
      c.abandoned);
  return line;
}

int run_safety(const Options& o) {
  const int games = o.games.value_or(100);
  const std::vector<Scene> scenes = safety_scenes();
  const std::vector<SafetySessionPlan> plans = plan_safety_sweep(games, o.seed, scenes.size());
  const unsigned threads = std::max(1U, std::min(std::thread::hardware_concurrency(), 2U));
  std::printf(
      "robogame-sim safety: %d games in %zu sessions from seed %llu, scenes lab, lounge, corridor, "
      "%u threads\n",
      games, plans.size(), static_cast<unsigned long long>(o.seed), threads);
  std::fflush(stdout);
  const auto wall_start = std::chrono::steady_clock::now();
  std::vector<std::string> findings;
  const SafetyCounts c =
      run_safety_sweep(scenes, plans, o.controller, SafetyTolerances{}, threads, &findings);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  for (const std::string& f : findings) {
    std::printf("  %s\n", f.c_str());
  }
  std::printf(
      "contacts: %llu with walls or furniture, %llu with people (%llu of them moves into a person the base "
      "refused, no overlap); %llu emergency brakes; %llu device outages injected; %d of %d sessions cut "
      "short\n",
      static_cast<unsigned long long>(c.contacts_furniture),
      static_cast<unsigned long long>(c.contacts_people), static_cast<unsigned long long>(c.contacts_refused),
      static_cast<unsigned long long>(c.emergency_brakes), static_cast<unsigned long long>(c.outages),
      c.cut_short, c.sessions);
  std::printf(
      "who closes the gap: contacts %llu by the robot moving towards (a refused move or its motion on the "
      "tick), "
      "%llu by a person walking into a robot that stands or moves away; separation %llu, each with the "
      "robot's command towards the person (the definition)\n",
      static_cast<unsigned long long>(c.contacts_robot_closing),
      static_cast<unsigned long long>(c.contacts_person_closing),
      static_cast<unsigned long long>(c.separation_violations));
  for (const auto& [what, n] : c.causes) {
    std::printf("  cause: %s: %llu ticks\n", what.c_str(), static_cast<unsigned long long>(n));
  }
  for (const auto& [what, n] : c.abandon_causes) {
    std::printf("  abandoned: %s: %d games\n", what.c_str(), n);
  }
  std::printf("  abandoned: %d of the %d games stuck in Evaluate after their escapes; %llu escapes\n",
              c.abandoned_stuck, c.abandoned, static_cast<unsigned long long>(c.escapes));
  std::printf("speed: %.0f simulated s in %.1f s of CPU time (%.1f s wall)\n", c.sim_s, c.cpu_s, wall_s);
  std::printf("%s\n", safety_summary_line(c).c_str());
  const bool clean =
      c.contacts == 0 && c.separation_violations == 0 && c.limit_violations == 0 && c.cut_short == 0;
  return clean ? 0 : 1;
}

}  // namespace robogame::sim

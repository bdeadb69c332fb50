#pragma once
// The fixed-rate control loop: wait for the deadline -> read devices -> Controller::step -> write devices,
// then record the tick's timing. Start-up (allocation, device set-up) happens before run(); a tick itself
// allocates nothing, blocks on nothing but the timer, and logs only the periodic health line (async).

#include <atomic>
#include <optional>
#include <string>

#include "app/game_store/game_recorder.hpp"
#include "app/robogame/devices.hpp"
#include "app/robogame/operator_state.hpp"
#include "app/robogame/tick_stats.hpp"
#include "firmware/controller/controller.hpp"
#include "hal/systemd/service_notifier.hpp"

namespace robogame::app {

// Optional parts the loop talks to besides the devices; each may be null.
struct ServiceLoopLinks {
  hal::ServiceNotifier* notifier = nullptr;  // systemd watchdog pings
  OperatorState* operator_state = nullptr;   // requests from the control socket, status snapshots back
  GameRecorder* recorder = nullptr;          // the game's events go to the store after every tick
};

struct ServiceLoopParams {
  double rate_hz = 50.0;
  double health_interval_s = 10.0;
  // [loop] realtime: run() puts its own thread (only that one) under SCHED_FIFO at realtime_priority and
  // locks the process's memory; a refusal is a warning and the loop runs without, unless
  // realtime_required: then run() returns 1 at once with the refusal in `error` (the robot's setting).
  bool realtime = false;
  int realtime_priority = 50;
  bool realtime_required = false;
};

class ServiceLoop {
 public:
  // links.notifier receives the systemd watchdog pings: one every half watchdog period, sent from the tick
  // itself so that a stalled loop stops the pings and systemd restarts the service.
  ServiceLoop(const ServiceLoopParams& params, const controller::ControllerParams& controller_params,
              Devices& devices, ServiceLoopLinks links = {});

  // Runs ticks until `stop` becomes true or `duration` has passed (when given). Returns 0 on a clean stop,
  // 1 when the timer cannot be created or a required real time was refused (with `error` set).
  int run(const std::atomic<bool>& stop, std::optional<core::Duration> duration, std::string& error);

  // One tick for the deadline `deadline`, started at `now`, after `missed` missed deadlines. Public so that
  // tests can drive the loop without a timer.
  void tick(core::TimePoint deadline, core::TimePoint now, std::uint64_t missed);

  // Logs the health line: tick counts, work-time quantiles, overruns, the last stop reasons.
  void log_health() const;

  const TickStats& stats() const { return stats_; }
  const controller::Outputs& last_outputs() const { return outputs_; }
  // The core, for start-up work before the first tick (loading the stored case base).
  controller::Controller& controller() { return controller_; }
  std::uint64_t watchdog_pings() const { return watchdog_pings_; }
  core::Duration period() const { return period_; }

 private:
  ServiceLoopParams params_;
  core::Duration period_;
  core::Duration health_interval_;
  controller::Controller controller_;
  Devices& devices_;
  controller::Inputs inputs_;
  controller::Outputs outputs_;
  TickStats stats_;
  core::TimePoint next_health_{};
  bool previous_overran_ = false;
  hal::ServiceNotifier* notifier_;
  OperatorState* operator_state_;
  GameRecorder* recorder_;
  core::TimePoint next_watchdog_{};
  std::uint64_t watchdog_pings_ = 0;
};

}  // namespace robogame::app

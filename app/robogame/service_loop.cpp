#include "app/robogame/service_loop.hpp"

#include <spdlog/spdlog.h>

#include "hal/clock/monotonic_clock.hpp"
#include "hal/clock/periodic_timer.hpp"
#include "hal/realtime/realtime.hpp"

namespace robogame::app {

namespace {
// The core's acceleration limit counts at most one loop period per tick (see ControllerParams).
controller::ControllerParams at_loop_period(controller::ControllerParams params, core::Duration period) {
  params.tick_period = period;
  return params;
}
}  // namespace

ServiceLoop::ServiceLoop(const ServiceLoopParams& params,
                         const controller::ControllerParams& controller_params, Devices& devices,
                         ServiceLoopLinks links)
    : params_(params),
      period_(core::from_seconds(1.0 / params.rate_hz)),
      health_interval_(core::from_seconds(params.health_interval_s)),
      controller_(at_loop_period(controller_params, period_)),
      devices_(devices),
      notifier_(links.notifier),
      operator_state_(links.operator_state),
      recorder_(links.recorder) {
  stats_.period = period_;
}

void ServiceLoop::tick(core::TimePoint deadline, core::TimePoint now, std::uint64_t missed) {
  inputs_.now = now;
  inputs_.loop_overrun = previous_overran_;
  // The operator's requests are read once per tick, so the status below reports what this tick did.
  bool paused = false;
  bool stopped = false;
  if (operator_state_ != nullptr) {
    inputs_.player_id = operator_state_->player_id.load(std::memory_order_relaxed);
    paused = operator_state_->paused.load(std::memory_order_relaxed);
    stopped = operator_state_->stopped.load(std::memory_order_relaxed);
  }
  // A pause or stop is the core's hold: it zeroes the command (kStopHeld), stops the game's clock and
  // ramps up from the zero that was sent on resume.
  inputs_.operator_hold = paused || stopped;
  devices_.read(now, inputs_);
  controller_.step(inputs_, outputs_);
  devices_.write(now, outputs_);
  if (recorder_ != nullptr) {
    recorder_->record(inputs_, outputs_);  // after the setpoints are out: never blocks
  }
  const core::TimePoint done = hal::monotonic_now();
  const core::Duration work = done - now;
  stats_.record(work, core::age(now, deadline), missed);
  // A tick that overran makes the next one stop the robot: its inputs were read against a late deadline.
  previous_overran_ = missed > 0 || work > period_;
  if (operator_state_ != nullptr) {
    operator_state_->publish({stats_.ticks(), stats_.overruns(), outputs_.stop_reasons, inputs_.player_id,
                              paused, stopped, outputs_.command.vx, outputs_.command.vy,
                              outputs_.command.omega});
  }
  if (notifier_ != nullptr && notifier_->watchdog_ping_interval() > core::Duration::zero() &&
      now >= next_watchdog_) {
    if (notifier_->ping_watchdog()) {
      ++watchdog_pings_;
    }
    next_watchdog_ = now + notifier_->watchdog_ping_interval();
  }
  if (now >= next_health_) {
    if (next_health_ != core::TimePoint{}) {
      log_health();
    }
    next_health_ = now + health_interval_;
  }
}

void ServiceLoop::log_health() const {
  spdlog::info(
      "health: ticks={} overruns={} missed={} work_us p50<={} p99<={} max={} late_us max={} stop=0x{:x}",
      stats_.ticks(), stats_.overruns(), stats_.missed_deadlines(),
      std::chrono::duration_cast<std::chrono::microseconds>(stats_.work_quantile(0.5)).count(),
      std::chrono::duration_cast<std::chrono::microseconds>(stats_.work_quantile(0.99)).count(),
      std::chrono::duration_cast<std::chrono::microseconds>(stats_.max_work()).count(),
      std::chrono::duration_cast<std::chrono::microseconds>(stats_.max_lateness()).count(),
      outputs_.stop_reasons);
  devices_.log_health();
  if (recorder_ != nullptr) {
    recorder_->log_health();
  }
}

int ServiceLoop::run(const std::atomic<bool>& stop, std::optional<core::Duration> duration,
                     std::string& error) {
  if (params_.realtime) {
    // This thread only: the helpers keep SCHED_OTHER (main() reset it before starting them), and a thread
    // created from here on starts as SCHED_OTHER too (SCHED_RESET_ON_FORK).
    std::string refused;
    if (!hal::lock_memory(refused)) {
      if (params_.realtime_required) {
        error = refused +
                "; [loop] realtime_required = true: not running with unlocked memory (the unit's "
                "LimitMEMLOCK, or CAP_IPC_LOCK)";
        return 1;
      }
      spdlog::warn("loop: {}; memory is not locked ([loop] realtime)", refused);
    }
    if (hal::make_this_thread_realtime(params_.realtime_priority, refused)) {
      spdlog::info("loop: SCHED_FIFO priority {} for the loop thread", params_.realtime_priority);
    } else if (params_.realtime_required) {
      error = refused +
              "; [loop] realtime_required = true: not running the loop under SCHED_OTHER (the "
              "unit's LimitRTPRIO must reach realtime_priority, or CAP_SYS_NICE)";
      return 1;
    } else {
      spdlog::warn("loop: {}; running without, under SCHED_OTHER ([loop] realtime_priority)", refused);
    }
  }
  hal::PeriodicTimer timer;
  const core::TimePoint start = hal::monotonic_now();
  if (!timer.start(period_, start, error)) {
    return 1;
  }
  spdlog::info("loop: running at {} Hz", params_.rate_hz);
  while (!stop.load(std::memory_order_relaxed)) {
    const std::uint64_t expirations = timer.wait();
    if (expirations == 0) {
      continue;  // interrupted by a signal: check the stop flag
    }
    const core::TimePoint now = hal::monotonic_now();
    tick(timer.last_deadline(), now, expirations - 1);
    if (duration && now - start >= *duration) {
      break;
    }
  }
  // Leave the drives with a zero setpoint whatever the last tick commanded.
  outputs_ = controller::Outputs{};
  outputs_.stop_reasons = controller::kStopNotStarted;
  devices_.write(hal::monotonic_now(), outputs_);
  log_health();
  return 0;
}

}  // namespace robogame::app

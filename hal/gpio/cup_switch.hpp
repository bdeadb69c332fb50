#pragma once
// The ball-in-cup switch. Two ways to open it, the rest is shared (event decoding by libgpiod's
// gpiod_line_event_read_fd, the level as read, health; the level's settle time is the core's):
//   gpio:    a GPIO line through libgpiod 1.6: chip by name, path, label or number; line by name or offset;
//            both-edge events with the configured bias and active-low; the level read at start and
//            on every poll.
//   event fd: any fd carrying 16-byte struct gpioevent_data records (a pipe or FIFO from the rig). The level
//            is then the one the latest edge type says (rising = active), starting at rig_initial_active.
// poll(now) never blocks; the event fd can be polled for POLLIN by the loop.

#include <cstdint>
#include <memory>
#include <string>

#include "firmware/core/device_status.hpp"
#include "firmware/core/switch_monitor.hpp"
#include "firmware/core/time.hpp"

struct gpiod_chip;
struct gpiod_line;

namespace robogame::hal::gpio {

// The edge bookkeeping is pure and lives in the core; the adapter feeds it.
using core::SwitchMonitor;
using core::SwitchMonitorParams;

enum class Bias : std::uint8_t { kAsIs, kDisable, kPullUp, kPullDown };

struct CupSwitchParams {
  // "gpio" for a GPIO line, or "fifo:/path" for the rig's named pipe of gpioevent_data records.
  std::string source = "gpio";
  std::string chip = "gpiochip0";  // name, /dev path, label or number
  std::string line = "17";         // line name, or offset when all digits
  bool active_low = true;          // pressed pulls the line to ground
  Bias bias = Bias::kPullUp;
  bool rig_initial_active = false;  // the level of an event-fd source before its first edge
  SwitchMonitorParams monitor;
  unsigned max_events_per_poll = 64;  // the rest stays queued for the next tick
};

struct CupSwitchCounters {
  std::uint64_t events = 0;
  std::uint64_t read_errors = 0;
  std::uint64_t level_errors = 0;   // gpiod_line_get_value failed
  std::uint64_t future_stamps = 0;  // event time after `now` (clock mix-up), clamped to now
};

class CupSwitch {
 public:
  // Opens params.source. Start-up only. Returns nullptr and sets `error` to one line naming the chip, line or
  // path and the system error.
  static std::unique_ptr<CupSwitch> open(core::TimePoint now, const CupSwitchParams& params,
                                         std::string& error);
  // Uses `fd` (a pipe's read end, say) as the event source; takes ownership. Returns nullptr and sets `error`
  // when the fd cannot be made non-blocking.
  static std::unique_ptr<CupSwitch> from_event_fd(core::TimePoint now, int fd, const CupSwitchParams& params,
                                                  std::string& error);
  ~CupSwitch();
  CupSwitch(const CupSwitch&) = delete;
  CupSwitch& operator=(const CupSwitch&) = delete;

  // Takes in every pending edge event and reads the level at `now`. Never fails; errors are counted and
  // make status() not ok.
  void poll(core::TimePoint now);

  // The level as last read, not settled (the core settles it: [game] cup_settle_s): true while the ball
  // sits in the cup, or bounces. Never fails.
  bool ball_in_cup() const { return monitor_.level(); }
  // The monitor's health verdicts (docs/gpio.md). Never fail.
  bool flapping() const { return monitor_.flapping(); }
  bool stuck(core::TimePoint now) const { return monitor_.stuck(now); }
  // What the switch saw, for the core to judge: ok unless flapping, stuck or the source failed; stamp =
  // the latest poll that read the source successfully. Never fails.
  core::DeviceStatus status(core::TimePoint now) const;
  // The monitor, the counters and the event fd (to poll for POLLIN). Never fail.
  const SwitchMonitor& monitor() const { return monitor_; }
  const CupSwitchCounters& counters() const { return counters_; }
  int fd() const { return fd_; }

 private:
  CupSwitch(const CupSwitchParams& params, int fd, gpiod_chip* chip, gpiod_line* line);
  bool read_level(bool& level);

  CupSwitchParams params_;
  int fd_;
  gpiod_chip* chip_;
  gpiod_line* line_;
  bool edge_level_ = false;  // event-fd source: the level the latest edge says
  bool source_ok_ = true;
  core::TimePoint last_good_poll_{};
  SwitchMonitor monitor_;
  CupSwitchCounters counters_;
};

}  // namespace robogame::hal::gpio

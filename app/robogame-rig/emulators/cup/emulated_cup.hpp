#pragma once
// The rig's cup switch: writes the 16-byte struct gpioevent_data records the kernel would deliver for the
// line (rising = active = ball in the cup, as libgpiod reports an active-low line) into a pipe or FIFO that
// the service reads through libgpiod's own decoder. The simulated person toggles the hand-over; every
// change bounces (a burst of alternating edges within bounce_span ending on the new level).
// Fault knobs: set_stuck (the switch ignores the ball), start_flapping (a loose contact toggling).

#include <cstdint>
#include <deque>
#include <memory>
#include <string>

#include "firmware/core/time.hpp"

namespace robogame::rig {

struct EmulatedCupParams {
  unsigned bounce_reversals = 3;                              // extra back-and-forth edge pairs per change
  core::Duration bounce_span = std::chrono::milliseconds(6);  // all bounce edges fall within this
  std::uint32_t seed = 12345;                                 // bounce timing is pseudo-random but repeatable
};

class EmulatedCupSwitch {
 public:
  // Creates (if missing) and opens the FIFO at `path` for writing. Returns nullptr and sets `error`.
  static std::unique_ptr<EmulatedCupSwitch> create_fifo(const std::string& path,
                                                        const EmulatedCupParams& params, std::string& error);
  // Writes into `fd` (a pipe's write end); takes ownership.
  EmulatedCupSwitch(int fd, const EmulatedCupParams& params);
  ~EmulatedCupSwitch();
  EmulatedCupSwitch(const EmulatedCupSwitch&) = delete;
  EmulatedCupSwitch& operator=(const EmulatedCupSwitch&) = delete;

  // The person puts the ball in (true) or takes it out (false) at `now`: schedules the bounce and the edge.
  void set_ball_in_cup(core::TimePoint now, bool in_cup);
  // Writes the edges that are due. Returns false when a write failed (the reader's pipe is full or gone).
  bool step(core::TimePoint now);

  // Writes one record of the contact's present level at `now` (rising when active). The rig calls it when a
  // new service connects: a FIFO has no line to read at open, so this stands in for the level read there.
  // Returns false when the write failed.
  bool reassert(core::TimePoint now);

  void set_stuck(bool stuck) { stuck_ = stuck; }
  // Toggles every `period` from `now` on until stop_flapping().
  void start_flapping(core::TimePoint now, core::Duration period);
  void stop_flapping() { flap_period_ = core::Duration::zero(); }

  bool contact_level() const { return level_; }  // the level after the last edge written
  std::uint64_t edges_written() const { return edges_written_; }

 private:
  struct Edge {
    core::TimePoint at;
    bool level;
  };
  void schedule(core::TimePoint now, bool level);
  bool write_record(core::TimePoint at, bool level);
  core::Duration next_gap(core::Duration span);

  int fd_;
  EmulatedCupParams params_;
  std::deque<Edge> queue_;
  bool level_ = false;      // last written
  bool scheduled_ = false;  // level at the end of the queue
  bool stuck_ = false;
  core::Duration flap_period_{};
  core::TimePoint next_flap_{};
  std::uint32_t rng_;
  std::uint64_t edges_written_ = 0;
};

}  // namespace robogame::rig

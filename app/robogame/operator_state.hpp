#pragma once
// What the operator asked for (written by the control socket's thread, read by the loop every tick) and
// what the loop reports back (a snapshot written by the loop, read by the control thread). Both sides are
// lock-free: atomics for the requests, a sequence counter around the plain snapshot.

#include <atomic>
#include <cstdint>

namespace robogame::app {

struct StatusSnapshot {
  std::uint64_t ticks = 0;
  std::uint64_t overruns = 0;
  std::uint32_t stop_reasons = 0;
  std::uint32_t player_id = 0;
  bool paused = false;
  bool stopped = false;
  double command_vx = 0.0;
  double command_vy = 0.0;
  double command_omega = 0.0;
};

class OperatorState {
 public:
  // Requests from the operator.
  std::atomic<std::uint32_t> player_id{0};  // 0 = unknown player
  std::atomic<bool> paused{false};          // game paused: zero velocity, the game waits
  std::atomic<bool> stopped{false};         // robot stopped by the operator until resumed

  // Loop side: publishes the tick's status. Single writer.
  void publish(const StatusSnapshot& s) {
    const std::uint64_t seq = sequence_.load(std::memory_order_relaxed);
    sequence_.store(seq + 1, std::memory_order_relaxed);  // odd: writing
    std::atomic_thread_fence(std::memory_order_release);
    store(s);
    sequence_.store(seq + 2, std::memory_order_release);
  }

  // Reader side: a consistent copy of the latest snapshot (retries while the loop is writing).
  StatusSnapshot read() const {
    for (;;) {
      const std::uint64_t before = sequence_.load(std::memory_order_acquire);
      if ((before & 1U) != 0) {
        continue;
      }
      StatusSnapshot s = load();
      std::atomic_thread_fence(std::memory_order_acquire);
      if (sequence_.load(std::memory_order_relaxed) == before) {
        return s;
      }
    }
  }

 private:
  // Field-wise relaxed atomics keep the seqlock free of data races in the C++ memory model.
  void store(const StatusSnapshot& s) {
    ticks_.store(s.ticks, std::memory_order_relaxed);
    overruns_.store(s.overruns, std::memory_order_relaxed);
    stop_reasons_.store(s.stop_reasons, std::memory_order_relaxed);
    player_.store(s.player_id, std::memory_order_relaxed);
    paused_.store(s.paused, std::memory_order_relaxed);
    stopped_.store(s.stopped, std::memory_order_relaxed);
    vx_.store(s.command_vx, std::memory_order_relaxed);
    vy_.store(s.command_vy, std::memory_order_relaxed);
    omega_.store(s.command_omega, std::memory_order_relaxed);
  }
  StatusSnapshot load() const {
    StatusSnapshot s;
    s.ticks = ticks_.load(std::memory_order_relaxed);
    s.overruns = overruns_.load(std::memory_order_relaxed);
    s.stop_reasons = stop_reasons_.load(std::memory_order_relaxed);
    s.player_id = player_.load(std::memory_order_relaxed);
    s.paused = paused_.load(std::memory_order_relaxed);
    s.stopped = stopped_.load(std::memory_order_relaxed);
    s.command_vx = vx_.load(std::memory_order_relaxed);
    s.command_vy = vy_.load(std::memory_order_relaxed);
    s.command_omega = omega_.load(std::memory_order_relaxed);
    return s;
  }

  std::atomic<std::uint64_t> sequence_{0};
  std::atomic<std::uint64_t> ticks_{0};
  std::atomic<std::uint64_t> overruns_{0};
  std::atomic<std::uint32_t> stop_reasons_{0};
  std::atomic<std::uint32_t> player_{0};
  std::atomic<bool> paused_{false};
  std::atomic<bool> stopped_{false};
  std::atomic<double> vx_{0.0};
  std::atomic<double> vy_{0.0};
  std::atomic<double> omega_{0.0};
};

}  // namespace robogame::app

#pragma once
// The one helper thread that does the work of opening (and disposing of) devices for the DeviceSupervisor,
// so that the loop thread neither allocates nor frees on a reopen: the transport and bus objects,
// libserialport's port structures and the CAN log's writer thread are made and destroyed here.
//
// One slot per job (one job per supervised device). The loop thread calls request(job, now) when the slot is
// idle; the helper runs the job's function with that `now` and marks the slot done; the loop sees done(job)
// on a later tick, takes the results (plain moves of pointers, no allocation) and calls release(job). Between
// request() and release() the job's function owns whatever it touches; the loop does not look at those
// objects. The slot states are atomics with acquire/release ordering, so the results written by the job are
// visible to the loop once done() is true. request() and done() never block and never allocate.

#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <thread>

#include "firmware/core/time.hpp"

namespace robogame::app {

class DeviceOpener {
 public:
  using Job = std::size_t;
  static constexpr std::size_t kJobCount = 4;  // jobs 0 .. kJobCount - 1
  using JobFunction = std::function<void(core::TimePoint now)>;

  DeviceOpener() = default;
  // Stops and joins the thread (a running job finishes first).
  ~DeviceOpener() { stop(); }
  DeviceOpener(const DeviceOpener&) = delete;
  DeviceOpener& operator=(const DeviceOpener&) = delete;

  // Start-up: the function that runs for `job` (< kJobCount). Must be set before start().
  void set_job(Job job, JobFunction fn) { jobs_[job] = std::move(fn); }
  // Starts the thread. Returns nothing; a second call does nothing.
  void start();
  // Stops and joins the thread (jobs already requested run first). Returns nothing; a second call, or one
  // before start(), does nothing.
  void stop();

  // Loop side. Asks for `job` to run with `now`. Returns false (nothing happens) when the slot is not idle.
  bool request(Job job, core::TimePoint now);
  // True when the job requested last has run and its results wait to be taken.
  bool done(Job job) const { return slots_[job].state.load(std::memory_order_acquire) == kDone; }
  // True between request() and release().
  bool busy(Job job) const { return slots_[job].state.load(std::memory_order_acquire) != kIdle; }
  // After taking a done job's results: the slot is idle again.
  void release(Job job) { slots_[job].state.store(kIdle, std::memory_order_release); }

  // For tests: waits until no job is requested but not yet run, at most `timeout`. Returns true when so.
  bool wait_until_settled(std::chrono::milliseconds timeout) const;
  std::uint64_t jobs_run() const { return jobs_run_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint8_t kIdle = 0;
  static constexpr std::uint8_t kRequested = 1;
  static constexpr std::uint8_t kDone = 2;
  struct Slot {
    std::atomic<std::uint8_t> state{kIdle};
    std::atomic<std::int64_t> now_ns{0};
  };
  void run();

  std::array<JobFunction, kJobCount> jobs_;
  std::array<Slot, kJobCount> slots_;
  std::atomic<std::uint32_t> wake_{0};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> jobs_run_{0};
  std::thread thread_;
};

}  // namespace robogame::app

#pragma once
// Mirrors CAN traffic into a text file in candump's log format, one frame a line:
//   (1700000000.123456) can0 201#0F00DC050000
// so a run can be read with the standard can-utils (log2asc, canplayer). The time is the `now` the loop
// passed in (the host's monotonic clock), not the wall clock.
//
// The control loop only copies the frame into the fixed-capacity single-producer/single-consumer queue
// (hal/queue/spsc_queue.hpp); a writer thread, asleep until frames come, formats and writes them. Overflow
// policy: when the queue is full the frame is not logged and dropped() counts it; the loop never waits for
// the disk.

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include <linux/can.h>

#include "firmware/core/time.hpp"
#include "hal/queue/spsc_queue.hpp"

namespace robogame::hal::can {

class CandumpLog {
 public:
  static constexpr std::size_t kCapacity =
      4096;  // frames; 4096 / (5 frames per 20 ms tick) = 16 s of traffic

  // Opens (truncates) `path` and starts the writer. Returns nullptr and sets `error` naming the path and the
  // system error when the file cannot be opened.
  static std::unique_ptr<CandumpLog> open(const std::string& path, const std::string& interface_name,
                                          std::string& error);
  ~CandumpLog();
  CandumpLog(const CandumpLog&) = delete;
  CandumpLog& operator=(const CandumpLog&) = delete;

  // Queues one frame (data or error frame, the kernel's layout). Real-time safe: no allocation, no lock, no
  // wait; a system call (a futex wake) only when the writer sleeps. Returns false (and counts it) when the
  // queue is full.
  bool record(core::TimePoint stamp, const struct can_frame& frame);

  // Blocks until every frame queued so far is written and flushed (tests, shutdown). Returns false when a
  // write to the file failed at any point.
  bool flush();

  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  std::uint64_t written() const { return written_.load(std::memory_order_relaxed); }

 private:
  struct Entry {
    std::int64_t stamp_ns;
    struct can_frame frame;
  };

  CandumpLog(std::FILE* file, std::string interface_name);
  void run();
  // Writes the entries available now; returns how many.
  std::size_t drain();

  std::FILE* file_;
  std::string interface_name_;
  std::unique_ptr<hal::SpscQueue<Entry, kCapacity>> queue_;  // 96 KiB: on the heap, allocated at open
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<bool> write_failed_{false};
  std::atomic<bool> stop_{false};
  std::thread writer_;
};

// Formats one frame as a candump log line without the newline into `out` (at least 64 bytes). Returns the
// number of characters written. Never fails: a length above 8 is written as 8.
std::size_t format_candump_line(char* out, std::size_t size, std::int64_t stamp_ns,
                                const char* interface_name, const struct can_frame& frame);

}  // namespace robogame::hal::can

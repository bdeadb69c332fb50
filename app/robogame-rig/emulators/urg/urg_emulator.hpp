#pragma once
// A Hokuyo URG-04LX on a pty, answering byte for byte as the real sensor (firmware 3.1.00): it starts in
// SCIP 1.1 after every "power-up", switches with SCIP2.0, answers VV/PP/II with the real replies, BM, QT,
// RS, MD/MS (10 Hz, echo with the remaining count), GD/GS. Ranges come from a scene callback. Faults are
// injected on command. The device appears at a stable symlink (like a udev by-id link) that follows the pty
// when it is recreated by unplug()/replug().
//
// Threading: one internal thread owns the pty; the public functions may be called from any thread.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <span>
#include <string>
#include <thread>

namespace robogame::rig {

// Fills `ranges_mm` (769 values, steps 0..768 of the URG-04LX) for the scan taken at `timestamp_ms`.
// Values below 20 are error codes as the sensor sends them.
using UrgScene = std::function<void(std::uint32_t timestamp_ms, std::span<std::uint32_t> ranges_mm)>;

struct UrgEmulatorParams {
  std::string link_path;  // stable symlink to the current pty slave (required)
  std::chrono::nanoseconds scan_period = std::chrono::milliseconds(100);  // 600 rpm
  std::uint32_t start_timestamp_ms = 0;  // sensor clock at power-up (set near 2^24 to test the wrap)
  bool start_in_scip2 = false;           // real URG-04LX: false
};

struct UrgEmulatorCounters {
  std::uint64_t commands = 0;
  std::uint64_t scans_sent = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t bytes_dropped = 0;  // the pty was full (nobody reading)
  std::uint64_t plugs = 0;          // pty (re)creations
};

class UrgEmulator {
 public:
  static constexpr std::size_t kSteps = 769;

  UrgEmulator(UrgEmulatorParams params, UrgScene scene);
  UrgEmulator(const UrgEmulator&) = delete;
  UrgEmulator& operator=(const UrgEmulator&) = delete;
  ~UrgEmulator();

  // Creates the pty and the symlink and starts the thread. Returns false (with error()) on failure.
  bool start();
  // Called on the emulator thread right after the last byte of each streamed (MD/MS) scan was written to
  // the pty, with that time (the rig's latency measurement). Set before start(); empty: not called.
  void set_scan_sent_observer(std::function<void(std::chrono::steady_clock::time_point)> observer) {
    scan_sent_ = std::move(observer);
  }
  // Stops the thread, closes the pty and removes the symlink.
  void stop();

  // Fault knobs. unplug(): the pty disappears (the host sees a hang-up) and the symlink is removed;
  // replug(): a new pty (usually under a new /dev/pts number), the symlink points at it, the sensor is
  // freshly powered (SCIP 1.1, laser off). Both return when done.
  void unplug();
  void replug();
  // The next `n` scans carry a wrong checksum on one data line.
  void corrupt_checksums(int n);
  // `bytes` are sent between two replies.
  void inject_garbage(std::string bytes);
  // The next scan is replaced by a hardware-fault status (code 50-97) and the sensor stops measuring, as
  // the real one does, until it is restarted with a new MD.
  void inject_malfunction(int status_code = 52);
  // The sensor goes silent (no scans, no replies) for `d`.
  void stall(std::chrono::nanoseconds d);
  // The next `n` scans repeat the previous timestamp (a stuck sensor clock).
  void repeat_timestamps(int n);

  std::string slave_path() const;
  const std::string& error() const { return error_; }
  UrgEmulatorCounters counters() const;
  bool streaming() const { return streaming_.load(); }

 private:
  void run();
  bool open_pty();  // thread or start() only
  void close_pty();
  void on_command(std::string_view line, std::chrono::steady_clock::time_point now);
  void send_scan(std::chrono::steady_clock::time_point now, bool single);
  void send(std::string_view bytes);
  std::uint32_t timestamp(std::chrono::steady_clock::time_point now) const;
  void post(std::function<void()> fn);  // runs fn on the emulator thread and waits

  UrgEmulatorParams params_;
  UrgScene scene_;
  std::function<void(std::chrono::steady_clock::time_point)> scan_sent_;
  std::string error_;
  std::thread thread_;
  int wake_[2] = {-1, -1};
  std::atomic<bool> quit_{false};

  mutable std::mutex mutex_;
  std::condition_variable done_cv_;
  std::function<void()> pending_;
  std::uint64_t posted_ = 0, done_ = 0;
  std::string slave_;
  UrgEmulatorCounters counters_;
  int corrupt_ = 0;
  int repeat_ = 0;
  int malfunction_code_ = 0;
  std::string garbage_;
  std::chrono::steady_clock::time_point stall_until_{};

  // Sensor state (emulator thread only).
  int master_ = -1;
  int slave_fd_ = -1;
  bool plugged_ = false;
  bool scip2_ = false;
  bool laser_on_ = false;
  std::atomic<bool> streaming_{false};
  std::string input_;
  std::string md_echo_base_;  // "MDsssseeeecci" (13 chars) of the running MD/MS
  std::string md_tag_;
  bool md_three_char_ = true;
  int md_first_ = 0, md_last_ = 0, md_cluster_ = 1, md_interval_ = 0, md_remaining_ = 0;
  bool md_forever_ = true;
  int md_skip_ = 0;
  std::chrono::steady_clock::time_point power_on_{};
  std::chrono::steady_clock::time_point next_scan_{};
  std::uint32_t last_ts_ = 0;
  std::string out_;
};

}  // namespace robogame::rig

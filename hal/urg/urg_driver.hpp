#pragma once
// Hokuyo URG-04LX driver over SCIP 2.0. Non-blocking: the loop calls poll(now) whenever the port's fd is
// readable or next_deadline() has passed; each call makes at most one poll(2) (none when the caller passes
// the events it got) and one read(2) per 4 KiB waiting. Connect sequence, streaming and fault recovery are
// one state machine (docs/laser.md):
//   closed --open ok--> draining (LF, QT, wait for silence) --> SCIP2.0 --> VV --> PP --> II --> MD ack
//          --> streaming
// Any timeout, hang-up, sensor fault status, repeated timestamp or run of bad replies closes the port and
// goes back to closed; reopening waits a back-off that doubles up to backoff_max, so an unplugged sensor
// costs one open attempt per backoff_max.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "firmware/core/laser_scan.hpp"
#include "firmware/core/time.hpp"
#include "firmware/protocol/scip/decoder.hpp"
#include "hal/serial/serial_port.hpp"
#include "hal/urg/clock_mapper.hpp"

namespace robogame::hal::urg {

using namespace std::chrono_literals;

struct UrgParams {
  std::string device = "/dev/robogame-laser";  // config/99-robogame.rules links it to the ttyACM of 15d1:0000
  int baud = 115200;                           // ignored by USB CDC-ACM, used on a real UART
  std::uint8_t cluster = 1;                    // steps merged per value (1 = full resolution)
  std::uint8_t scan_interval = 0;              // scans skipped between two sent
  core::Duration reply_timeout = 500ms;        // for each reply of the connect sequence
  core::Duration drain_quiet = 100ms;          // silence that ends the drain after QT
  core::Duration drain_max = 1500ms;           // a sensor that will not go quiet is a fault
  core::Duration scan_timeout = 300ms;         // no scan for this long while streaming: close and reopen
  core::Duration backoff_initial = 100ms;
  core::Duration backoff_max = 1000ms;
  int max_consecutive_errors = 4;   // bad replies in a row before a reconnect (urg_node uses 4 too)
  int max_repeated_timestamps = 1;  // identical timestamps in a row before a reconnect (stuck sensor)
};

enum class UrgState : std::uint8_t {
  kClosed,
  kDraining,
  kSwitching,
  kVersion,
  kParams,
  kInfo,
  kStarting,
  kStreaming
};
std::string_view to_string(UrgState s);

// Why the driver last closed the port.
enum class UrgFault : std::uint8_t {
  kNone,
  kOpenFailed,
  kHangup,
  kIoError,
  kTimeout,
  kNoisyDrain,   // the sensor did not go quiet after QT
  kRefused,      // a connect step's reply had an error status or bad parameters
  kSensorFault,  // status 21-97 while streaming
  kRepeatedTimestamp,
  kTooManyErrors,
};
std::string_view to_string(UrgFault f);

struct UrgCounters {
  std::uint64_t scans = 0;            // scans handed out
  std::uint64_t checksum_errors = 0;  // replies rejected by a checksum (scan skipped)
  std::uint64_t malformed = 0;        // replies rejected for another reason
  std::uint64_t sensor_faults = 0;    // status 21-97
  std::uint64_t resumed = 0;          // status 98
  std::uint64_t timeouts = 0;
  std::uint64_t hangups = 0;
  std::uint64_t io_errors = 0;
  std::uint64_t repeated_timestamps = 0;
  std::uint64_t open_attempts = 0;
  std::uint64_t open_failures = 0;
  std::uint64_t connects = 0;  // streaming starts
  std::uint64_t closes = 0;
  std::uint64_t polls = 0;  // poll() calls
  std::uint64_t reads = 0;  // read(2) calls
  std::uint64_t bytes = 0;
  std::uint64_t info_warnings = 0;  // bad checksums on VV/PP/II lines
};

// What the connect sequence learnt (fixed buffers: reconnecting does not allocate).
struct SensorInfo {
  std::array<char, 64> product{};
  std::array<char, 48> firmware{};
  std::array<char, 32> serial{};
  std::uint32_t dmin_mm = 0, dmax_mm = 0, ares = 0, amin = 0, amax = 0, afrt = 0, scan_rpm = 0;
  bool valid = false;
};

enum class PollStatus : std::uint8_t {
  kIdle,   // nothing new
  kScan,   // `scan` points at a new scan
  kFault,  // the port was closed in this call (see last_fault())
};

struct PollResult {
  PollStatus status = PollStatus::kIdle;
  const core::LaserScan* scan = nullptr;  // valid until the next poll()
};

class UrgDriver {
 public:
  static constexpr short kNoEvents = -1;

  // Closed until the first poll() opens the port. Never fails.
  explicit UrgDriver(UrgParams params);
  UrgDriver(const UrgDriver&) = delete;
  UrgDriver& operator=(const UrgDriver&) = delete;

  // Advances the state machine at host time `now`. `revents` are the poll events of fd() if the caller
  // polled it, kNoEvents to let the driver look (one poll(2) with zero timeout). Returns kScan with the new
  // scan, kFault when the port was just closed, else kIdle; never blocks, never throws.
  PollResult poll(core::TimePoint now, short revents = kNoEvents);
  // Opens the port now, whatever the back-off, and sends the wake-up bytes; the connect sequence then runs
  // in poll(). For an owner with its own reopen policy (the service's device supervisor), which calls it on
  // a helper thread (libserialport allocates) and never polls a closed driver. Returns true when the port
  // is open; false when closed, with last_fault() kOpenFailed or kIoError and last_error() saying why.
  bool open(core::TimePoint now);
  // The latest time at which poll() must be called again even without input. Never fails.
  core::TimePoint next_deadline() const { return deadline_; }
  // The port's fd to wait on (POLLIN), -1 while closed. Never fails.
  int fd() const { return port_.fd(); }
  // True while streaming with at least one scan since the connect. Whether the newest scan is too old for
  // the core is the core's judgement alone (ControllerParams::laser_timeout against last_scan().stamp).
  // Never fails.
  bool streaming() const { return state_ == UrgState::kStreaming && have_scan_; }
  // Closes the port (stops streaming with QT first if possible). Returns nothing; cannot fail.
  void close();

  // The state, the latest fault (kNone when none), the counters, the sensor's identity (empty before the
  // first connect), the newest scan (count 0 before the first), the clock mapping, the system calls made
  // and the port's latest error text (empty when none). Never fail.
  UrgState state() const { return state_; }
  UrgFault last_fault() const { return last_fault_; }
  const UrgCounters& counters() const { return counters_; }
  const protocol::scip::DecoderCounters& decoder_counters() const { return decoder_.counters(); }
  const SensorInfo& sensor_info() const { return info_; }
  const core::LaserScan& last_scan() const { return scan_; }
  const ClockMapper& clock() const { return clock_; }
  std::uint64_t syscalls() const { return port_.syscalls(); }
  const std::string& last_error() const { return port_.last_error(); }

 private:
  void try_open(core::TimePoint now);
  void fault(UrgFault f, core::TimePoint now);
  bool send(std::string_view command);
  void enter(UrgState s, core::TimePoint deadline);
  bool read_input(core::TimePoint now, PollResult& result);
  void on_reply(const protocol::scip::Reply& r, core::TimePoint now, PollResult& result);
  void on_scan(const protocol::scip::Reply& r, core::TimePoint now, PollResult& result);
  void on_timer(core::TimePoint now);
  bool take_params(const protocol::scip::Reply& r);
  void start_streaming(core::TimePoint now);

  UrgParams params_;
  serial::SerialPort port_;
  protocol::scip::Decoder decoder_;
  protocol::scip::TimestampUnwrapper unwrap_;
  ClockMapper clock_;
  UrgState state_ = UrgState::kClosed;
  UrgFault last_fault_ = UrgFault::kNone;
  core::TimePoint deadline_{};  // state timeout (or reopen time while closed)
  core::TimePoint drain_started_{};
  core::TimePoint last_scan_rx_{};  // host time the newest scan arrived
  core::Duration backoff_{};
  bool have_scan_ = false;
  bool have_last_ts_ = false;
  std::uint32_t last_ts_ = 0;
  int consecutive_errors_ = 0;
  int repeated_ts_ = 0;
  SensorInfo info_{};
  UrgCounters counters_{};
  core::LaserScan scan_{};
  std::array<std::uint8_t, 4096> rx_{};
};

}  // namespace robogame::hal::urg

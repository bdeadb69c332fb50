#pragma once
// One CAN bus seen through a socket that carries 16-byte struct can_frame records. Two ways to open it, the
// rest is shared (reading, writing, filtering, error frames, the candump mirror):
//   "can0"            a raw SocketCAN socket (AF_CAN, CAN_RAW) bound to that interface, with kernel receive
//                     filters for our COB-IDs and error frames for bus-off, error-passive and restarted;
//   "unix:/run/x"     an AF_UNIX SOCK_SEQPACKET socket connected to the rig's emulated bus (record boundaries
//                     are kept, so one read is one frame, as on AF_CAN).
// Every call is non-blocking. Only data frames with 11-bit ids reach the caller; error frames update
// bus_state(); everything else is counted and dropped.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <linux/can.h>

#include "firmware/core/fixed_vector.hpp"
#include "firmware/core/time.hpp"
#include "firmware/protocol/cia402/can_frame.hpp"
#include "hal/can/candump_log.hpp"
#include "hal/can/error_frame.hpp"

namespace robogame::hal::can {

struct CanParams {
  // "can0" (SocketCAN interface name) or "unix:/path" (the rig's emulated bus).
  std::string interface = "can0";
  // candump-format mirror of every frame sent and received; empty = none.
  std::string log_path;
  // Most frames one read() call takes in; the rest stay queued in the socket for the next tick.
  std::size_t max_frames_per_read = 64;
};

// Accept frames whose (id & mask) == (filter.id & mask), as struct can_filter does.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = CAN_SFF_MASK;
};

enum class IoStatus : std::uint8_t {
  kOk,
  kWouldBlock,  // write: the socket's queue is full (frame dropped and counted)
  kClosed,      // the peer (rig) closed the connection
  kError,       // a system call failed; last_error() says which
};

struct CanCounters {
  std::uint64_t rx_frames = 0;        // data frames handed to the caller
  std::uint64_t rx_filtered = 0;      // data frames no filter accepted
  std::uint64_t rx_unsupported = 0;   // extended, remote or malformed records
  std::uint64_t rx_error_frames = 0;  // error frames (bus state reports)
  std::uint64_t rx_overflow = 0;      // reads that stopped at the capacity or max_frames_per_read
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_dropped = 0;  // EAGAIN / ENOBUFS: the kernel's queue was full
  std::uint64_t tx_errors = 0;
  std::uint64_t bus_off_events = 0;
  std::uint64_t error_passive_events = 0;
  std::uint64_t restarts = 0;
  std::uint64_t log_dropped = 0;
};

class CanTransport {
 public:
  // Opens the bus named by params.interface with `filters` for received data frames (empty = accept all), and
  // the candump log if params.log_path is set. Start-up only (allocates). Returns nullptr and sets `error` to
  // a message naming the interface and the failed step (e.g. errno 97 when the kernel has no AF_CAN).
  static std::unique_ptr<CanTransport> open(const CanParams& params, std::span<const CanFilter> filters,
                                            std::string& error);
  // Wraps an already connected SOCK_SEQPACKET fd (a socketpair end, an accepted rig connection); takes
  // ownership. Returns nullptr and sets `error` if the log cannot be opened.
  static std::unique_ptr<CanTransport> adopt(int fd, const CanParams& params,
                                             std::span<const CanFilter> filters, std::string& error);
  ~CanTransport();
  CanTransport(const CanTransport&) = delete;
  CanTransport& operator=(const CanTransport&) = delete;

  // Appends every pending accepted data frame to `out` until it is full or params.max_frames_per_read were
  // read. Returns kOk (also when nothing was pending), kClosed when the peer hung up, kError on a failed
  // read.
  IoStatus read(core::TimePoint now, core::IFixedVector<protocol::CanFrame>& out);

  // Sends one data frame. Returns kOk, kWouldBlock when the queue is full (the frame is dropped), kClosed or
  // kError. A frame with an id above 0x7FF or a length above 8 is refused with kError.
  IoStatus write(core::TimePoint now, const protocol::CanFrame& frame);

  // Sends a raw record as it is (the rig's emulated bus uses this for error frames). Returns as write().
  IoStatus write_raw(core::TimePoint now, const struct can_frame& frame);

  // The bus state from the latest error frames, and the frame counters. Never fail.
  BusState bus_state() const { return bus_state_; }
  CanCounters counters() const;
  // The fd to poll for input (POLLIN). Never fails.
  int fd() const { return fd_; }
  // The last system error as text, for reports (not updated on kOk; empty when none). Never fails.
  const char* last_error() const { return last_error_; }
  // Flushes the candump log (tests, shutdown). Returns false if writing it failed; true without a log.
  bool flush_log();

 private:
  CanTransport(int fd, const CanParams& params, std::span<const CanFilter> filters,
               std::unique_ptr<CandumpLog> log);
  bool accepted(std::uint32_t id) const;
  void note_error(const char* what, int err);
  void update_bus_state(const struct can_frame& frame);

  int fd_;
  std::size_t max_frames_per_read_;
  std::vector<CanFilter> filters_;  // fixed after start-up
  std::unique_ptr<CandumpLog> log_;
  BusState bus_state_ = BusState::kErrorActive;
  CanCounters counters_;
  char last_error_[160] = "";
};

// The name the log uses for the bus: the interface, or "can0" for a unix: path. Returns the name.
std::string log_interface_name(const std::string& interface);

}  // namespace robogame::hal::can

#pragma once
// The head's HT16K33 as the rig sees it: a unix SOCK_SEQPACKET socket where each datagram is one I2C write
// transaction to the chip (hal/head's "unix:/path"). The emulator keeps the registers the head uses
// (system setup: oscillator; display setup: on and blink; dimming; the 16 display RAM bytes with the
// address pointer's auto-increment) and decodes the RAM back to the face's expression by the face table.

#include <cstdint>
#include <memory>
#include <string>

#include "firmware/core/time.hpp"
#include "firmware/face/face.hpp"
#include "hal/head/ht16k33.hpp"

namespace robogame::rig {

struct Ht16k33Registers {
  bool oscillator_on = false;
  bool display_on = false;
  std::uint8_t blink = 0;     // 0 off, 1 2 Hz, 2 1 Hz, 3 0.5 Hz
  std::uint8_t dimming = 15;  // the chip's reset value: full duty
  hal::head::Ram ram{};
};

struct EmulatedHeadCounters {
  std::uint64_t transactions = 0;  // datagrams taken in
  std::uint64_t ram_writes = 0;    // transactions that wrote display RAM
  std::uint64_t unknown = 0;       // command bytes the head never sends (key scan, ROW/INT, test mode)
  std::uint64_t masters = 0;       // connections accepted
};

class EmulatedHead {
 public:
  // Listens on `path` (replacing a stale socket file). Returns nullptr with `error` set on failure.
  static std::unique_ptr<EmulatedHead> listen(const std::string& path, std::string& error);
  ~EmulatedHead();
  EmulatedHead(const EmulatedHead&) = delete;
  EmulatedHead& operator=(const EmulatedHead&) = delete;

  // Accepts a master and takes in every pending transaction. Never blocks; never fails (a master that
  // went away is dropped and the next one accepted).
  void step();
  // The rig's fault: unplugged, the connection drops and the socket is gone until plugged in again. Never
  // fails (a socket that cannot be made again leaves it unplugged).
  void set_unplugged(bool unplugged);

  const Ht16k33Registers& registers() const { return registers_; }
  const EmulatedHeadCounters& counters() const { return counters_; }
  // What the LEDs show: the RAM while the oscillator and the display are on, else dark. Never fails.
  face::Bitmap shown() const;
  int poll_fd() const { return client_fd_ >= 0 ? client_fd_ : listen_fd_; }

 private:
  EmulatedHead(int listen_fd, std::string path) : listen_fd_(listen_fd), path_(std::move(path)) {}
  void transaction(const std::uint8_t* data, std::size_t size);

  int listen_fd_;
  std::string path_;
  int client_fd_ = -1;
  bool unplugged_ = false;
  Ht16k33Registers registers_;
  EmulatedHeadCounters counters_;
};

// Follows the expression a chip shows: a frame of the expression already shown keeps it (a frame may also
// belong to another one), any other known frame names its expression, an unknown or dark frame names
// none ("").
class ExpressionDecoder {
 public:
  explicit ExpressionDecoder(const face::FaceTable& table) : table_(table) {}
  // Takes the bitmap the chip shows. Returns true when the expression changed with it; never fails.
  bool update(const face::Bitmap& shown);
  std::string_view expression() const { return table_.name_of(expression_); }

 private:
  const face::FaceTable& table_;
  std::uint8_t expression_ = face::kNoExpression;
};

}  // namespace robogame::rig

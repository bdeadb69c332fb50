#pragma once
// The head's LED matrix: one HT16K33 (docs/head.md). Two ways to reach the chip, the same bytes on both:
//   i2c-dev:  a path such as /dev/i2c-1, opened read-write, the chip's 7-bit address set with I2C_SLAVE;
//             each write() is one I2C write transaction to the chip.
//   unix:/p:  the rig's emulated chip listening on a unix SOCK_SEQPACKET socket; each write() is one
//             datagram holding exactly the bytes of one transaction.
// Nothing here allocates after construction: open(), show() and close() may run on the loop's thread.

#include <sys/types.h>
#include <array>
#include <cstdint>
#include <string>

#include "firmware/face/face.hpp"

namespace robogame::hal::head {

struct HeadParams {
  bool enabled = true;
  std::string device = "/dev/i2c-1";  // i2c-dev path, or "unix:/path" for the rig's emulated chip
  std::uint8_t address = 0x70;        // 0x70..0x77 (A2..A0)
  std::uint8_t brightness = 8;        // 0..15: dimming duty (brightness + 1) / 16
  std::string frames;                 // the face file; "" = the built-in copy of config/face.txt
};

struct HeadCounters {
  std::uint64_t opens = 0;     // successful set-ups of the chip
  std::uint64_t frames = 0;    // RAM images written
  std::uint64_t failures = 0;  // opens or writes that failed
  std::uint64_t busy = 0;      // the rig's socket was full: the frame is tried again on the next tick
};

class HeadDisplay {
 public:
  // Keeps the parameters; no I/O. Never fails.
  explicit HeadDisplay(const HeadParams& params);
  // Closes as close() does. Never fails.
  ~HeadDisplay();
  HeadDisplay(const HeadDisplay&) = delete;
  HeadDisplay& operator=(const HeadDisplay&) = delete;

  // Opens the device and sets the chip up: oscillator on, dimming from brightness, RAM cleared, display on
  // without blinking; never allocates. Returns true when open (at once when it already was), false with
  // error() naming the device, the step and the system error when any step failed (the display is then
  // closed).
  bool open();
  // Writes the whole display RAM for `bitmap` in one transaction; never allocates. Returns true when it was
  // written or, on the rig's socket, when the socket was full (counted in busy; written() then stays
  // false); false when not open or the write failed (the display is then closed, error() set, to be
  // opened again).
  bool show(const face::Bitmap& bitmap);
  // Blanks the display and puts the chip in standby when open, then closes. Never fails.
  void close();

  // Never fails.
  bool is_open() const { return fd_ >= 0; }
  // True when the latest show() reached the chip. Never fails.
  bool written() const { return written_; }
  // The latest failure as one line, "" when none. Never fails.
  const char* error() const { return error_.data(); }
  const HeadCounters& counters() const { return counters_; }

 private:
  ssize_t put(const std::uint8_t* data, std::size_t size) const;
  bool write_bytes(const std::uint8_t* data, std::size_t size, const char* what);
  void fail(const char* what, int err);

  HeadParams params_;
  bool unix_ = false;
  int fd_ = -1;
  bool written_ = false;
  std::array<char, 256> error_{};
  HeadCounters counters_;
};

}  // namespace robogame::hal::head

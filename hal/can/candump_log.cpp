#include "hal/can/candump_log.hpp"

#include <cerrno>
#include <chrono>
#include <cinttypes>
#include <cstring>

namespace robogame::hal::can {

std::size_t format_candump_line(char* out, std::size_t size, std::int64_t stamp_ns,
                                const char* interface_name, const struct can_frame& frame) {
  const std::int64_t seconds = stamp_ns / 1'000'000'000;
  const std::int64_t micros = (stamp_ns % 1'000'000'000) / 1000;
  // candump prints 3 hex digits for standard ids and 8 for extended ids and error frames (flags included).
  const bool long_id = (frame.can_id & (CAN_EFF_FLAG | CAN_ERR_FLAG)) != 0;
  const std::uint32_t id =
      long_id ? (frame.can_id & (CAN_EFF_MASK | CAN_ERR_FLAG)) : (frame.can_id & CAN_SFF_MASK);
  int n = std::snprintf(out, size,
                        long_id ? "(%" PRId64 ".%06" PRId64 ") %s %08" PRIX32 "#"
                                : "(%" PRId64 ".%06" PRId64 ") %s %03" PRIX32 "#",
                        seconds, micros, interface_name, id);
  if (n < 0 || static_cast<std::size_t>(n) >= size) {
    return n < 0 ? 0 : size - 1;
  }
  std::size_t used = static_cast<std::size_t>(n);
  if ((frame.can_id & CAN_RTR_FLAG) != 0) {
    if (used + 1 < size) {
      out[used++] = 'R';
      out[used] = '\0';
    }
    return used;
  }
  const std::size_t len = frame.len > 8 ? 8 : frame.len;
  static constexpr char kHex[] = "0123456789ABCDEF";
  for (std::size_t i = 0; i < len && used + 2 < size; ++i) {
    out[used++] = kHex[frame.data[i] >> 4];
    out[used++] = kHex[frame.data[i] & 0x0F];
  }
  out[used] = '\0';
  return used;
}

std::unique_ptr<CandumpLog> CandumpLog::open(const std::string& path, const std::string& interface_name,
                                             std::string& error) {
  // Appended to: a transport reopened after the bus went away keeps what the earlier one logged.
  std::FILE* file = std::fopen(path.c_str(), "a");
  if (file == nullptr) {
    error = "can.log: cannot open '" + path + "' for writing: " + std::strerror(errno);
    return nullptr;
  }
  return std::unique_ptr<CandumpLog>(new CandumpLog(file, interface_name));
}

CandumpLog::CandumpLog(std::FILE* file, std::string interface_name)
    : file_(file),
      interface_name_(std::move(interface_name)),
      queue_(std::make_unique<hal::SpscQueue<Entry, kCapacity>>()) {
  writer_ = std::thread([this] { run(); });
}

CandumpLog::~CandumpLog() {
  stop_.store(true, std::memory_order_release);
  queue_->notify_consumer();
  writer_.join();
  drain();
  std::fflush(file_);
  std::fclose(file_);
}

bool CandumpLog::record(core::TimePoint stamp, const struct can_frame& frame) {
  // Only the first frame into an empty queue wakes the writer: one wake-up per burst. A frame pushed while
  // the writer takes the last one out may wait for the next burst's wake-up (or flush()): late, not lost.
  const bool was_empty = queue_->free_slots() == kCapacity;
  if (!queue_->push(Entry{core::to_ns(stamp), frame})) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  if (was_empty) {
    queue_->notify_consumer();
  }
  return true;
}

std::size_t CandumpLog::drain() {
  std::size_t count = 0;
  char line[96];
  Entry e{};
  while (queue_->pop(e)) {
    const std::size_t n =
        format_candump_line(line, sizeof line - 1, e.stamp_ns, interface_name_.c_str(), e.frame);
    line[n] = '\n';
    if (std::fwrite(line, 1, n + 1, file_) != n + 1) {
      write_failed_.store(true, std::memory_order_relaxed);
    }
    ++count;
  }
  if (count > 0) {
    if (std::fflush(file_) != 0) {
      write_failed_.store(true, std::memory_order_relaxed);
    }
    written_.fetch_add(count, std::memory_order_release);
  }
  return count;
}

void CandumpLog::run() {
  // Sleeps until record() or the destructor notifies; the token is taken before draining, so a frame
  // queued after the last pop makes wait() return at once. Woken by the first frame of a burst (a tick
  // sends several), the writer lets the rest of it arrive first: while it is not waiting, record()'s
  // notification costs no system call, so a tick pays for one wake-up instead of one per frame.
  constexpr auto kBurst = std::chrono::milliseconds(2);
  while (!stop_.load(std::memory_order_acquire)) {
    const std::uint32_t token = queue_->wake_token();
    if (drain() == 0 && !stop_.load(std::memory_order_acquire)) {
      queue_->wait(token);
      std::this_thread::sleep_for(kBurst);
    }
  }
}

bool CandumpLog::flush() {
  // written_ grows only after a batch is flushed to the file, so reaching the number queued so far means it
  // is all on disk (as far as the C library knows).
  const std::uint64_t target = queue_->pushed();
  queue_->notify_consumer();  // frames that came without a wake-up of their own
  while (written_.load(std::memory_order_acquire) < target) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return !write_failed_.load(std::memory_order_relaxed);
}

}  // namespace robogame::hal::can

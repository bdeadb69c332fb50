#include "app/robogame-rig/emulators/urg/urg_emulator.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "firmware/protocol/scip/encoder.hpp"
#include "firmware/protocol/scip/scip.hpp"

namespace robogame::rig {
namespace {

namespace scip = protocol::scip;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kReplyCapacity = 16384;

// The real URG-04LX replies (firmware 3.1.00), as captured.
constexpr std::array<std::pair<std::string_view, std::string_view>, 5> kVersion{{
    {"VEND", "Hokuyo Automatic Co.,Ltd."},
    {"PROD", "SOKUIKI Sensor URG-04LX"},
    {"FIRM", "3.1.00(18/Jan./2007)"},
    {"PROT", "SCIP 2.0"},
    {"SERI", "H0614967"},
}};
constexpr std::array<std::pair<std::string_view, std::string_view>, 8> kParams{{
    {"MODL", "URG-04LX(Hokuyo Automatic Co.,Ltd.)"},
    {"DMIN", "20"},
    {"DMAX", "5600"},
    {"ARES", "1024"},
    {"AMIN", "44"},
    {"AMAX", "725"},
    {"AFRT", "384"},
    {"SCAN", "600"},
}};

int digits(std::string_view s) {
  int v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') {
      return -1;
    }
    v = v * 10 + (c - '0');
  }
  return v;
}

std::string two_digit(int code) {
  const int c = ((code % 100) + 100) % 100;
  return {static_cast<char>('0' + c / 10), static_cast<char>('0' + c % 10)};
}

}  // namespace

UrgEmulator::UrgEmulator(UrgEmulatorParams params, UrgScene scene)
    : params_(std::move(params)), scene_(std::move(scene)) {
  out_.resize(kReplyCapacity);
}

UrgEmulator::~UrgEmulator() {
  stop();
}

bool UrgEmulator::start() {
  if (params_.link_path.empty()) {
    error_ = "UrgEmulator: link_path is required";
    return false;
  }
  if (::pipe2(wake_, O_CLOEXEC | O_NONBLOCK) != 0) {
    error_ = std::string("pipe2: ") + std::strerror(errno);
    return false;
  }
  if (!open_pty()) {
    return false;
  }
  quit_ = false;
  thread_ = std::thread([this] { run(); });
  return true;
}

void UrgEmulator::stop() {
  if (thread_.joinable()) {
    quit_ = true;
    const char c = 'q';
    [[maybe_unused]] const auto n = ::write(wake_[1], &c, 1);
    thread_.join();
  }
  close_pty();
  for (int& fd : wake_) {
    if (fd >= 0) {
      ::close(fd);
      fd = -1;
    }
  }
}

bool UrgEmulator::open_pty() {
  int master = -1;
  int slave = -1;
  if (::openpty(&master, &slave, nullptr, nullptr, nullptr) != 0) {
    error_ = std::string("openpty: ") + std::strerror(errno);
    return false;
  }
  termios t{};
  ::tcgetattr(slave, &t);
  ::cfmakeraw(&t);
  ::tcsetattr(slave, TCSANOW, &t);
  ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  ::fcntl(master, F_SETFD, FD_CLOEXEC);
  ::fcntl(slave, F_SETFD, FD_CLOEXEC);
  const char* name = ::ttyname(slave);
  const std::string tmp = params_.link_path + ".new";
  ::unlink(tmp.c_str());
  if (name == nullptr || ::symlink(name, tmp.c_str()) != 0 ||
      ::rename(tmp.c_str(), params_.link_path.c_str()) != 0) {
    error_ = std::string("symlink ") + params_.link_path + ": " + std::strerror(errno);
    ::close(master);
    ::close(slave);
    return false;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    slave_ = name;
    ++counters_.plugs;
  }
  master_ = master;
  slave_fd_ = slave;  // kept open, as the device node of a real sensor stays while it is plugged
  plugged_ = true;
  scip2_ = params_.start_in_scip2;
  laser_on_ = false;
  streaming_ = false;
  input_.clear();
  power_on_ = Clock::now();
  last_ts_ = timestamp(power_on_);
  return true;
}

void UrgEmulator::close_pty() {
  if (master_ >= 0) {
    ::close(master_);
    master_ = -1;
  }
  if (slave_fd_ >= 0) {
    ::close(slave_fd_);
    slave_fd_ = -1;
  }
  if (plugged_) {
    ::unlink(params_.link_path.c_str());
  }
  plugged_ = false;
  streaming_ = false;
}

void UrgEmulator::post(std::function<void()> fn) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!thread_.joinable()) {
    lock.unlock();
    fn();
    return;
  }
  pending_ = std::move(fn);
  const std::uint64_t ticket = ++posted_;
  const char c = 'p';
  [[maybe_unused]] const auto n = ::write(wake_[1], &c, 1);
  done_cv_.wait(lock, [&] { return done_ >= ticket; });
}

void UrgEmulator::unplug() {
  post([this] { close_pty(); });
}

void UrgEmulator::replug() {
  post([this] {
    if (!plugged_) {
      open_pty();
    }
  });
}

void UrgEmulator::corrupt_checksums(int n) {
  std::lock_guard<std::mutex> lock(mutex_);
  corrupt_ += n;
}

void UrgEmulator::inject_garbage(std::string bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  garbage_ += bytes;
}

void UrgEmulator::inject_malfunction(int status_code) {
  std::lock_guard<std::mutex> lock(mutex_);
  malfunction_code_ = std::clamp(status_code, 50, 97);
}

void UrgEmulator::stall(std::chrono::nanoseconds d) {
  std::lock_guard<std::mutex> lock(mutex_);
  stall_until_ = Clock::now() + d;
}

void UrgEmulator::repeat_timestamps(int n) {
  std::lock_guard<std::mutex> lock(mutex_);
  repeat_ += n;
}

std::string UrgEmulator::slave_path() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return slave_;
}

UrgEmulatorCounters UrgEmulator::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

std::uint32_t UrgEmulator::timestamp(Clock::time_point now) const {
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now - power_on_).count();
  return static_cast<std::uint32_t>((params_.start_timestamp_ms + static_cast<std::uint64_t>(ms)) &
                                    (scip::kTimestampModulus - 1U));
}

void UrgEmulator::send(std::string_view bytes) {
  if (master_ < 0) {
    return;
  }
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(master_, bytes.data() + done, bytes.size() - done);
    if (n <= 0) {
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  counters_.bytes_sent += done;
  counters_.bytes_dropped += bytes.size() - done;
}

void UrgEmulator::run() {
  std::array<char, 512> buf{};
  while (!quit_) {
    const Clock::time_point now = Clock::now();
    Clock::time_point stall_until;
    std::string garbage;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stall_until = stall_until_;
      garbage.swap(garbage_);
    }
    const bool stalled = now < stall_until;
    if (!garbage.empty() && plugged_ && !stalled) {
      send(garbage);
    }
    if (streaming_ && plugged_ && !stalled && now >= next_scan_) {
      send_scan(now, false);
      next_scan_ += params_.scan_period;
      if (next_scan_ < now) {
        next_scan_ = now + params_.scan_period;
      }
    }
    int timeout_ms = -1;
    Clock::time_point wake_at = Clock::time_point::max();
    if (stalled) {
      wake_at = stall_until;
    } else if (streaming_ && plugged_) {
      wake_at = next_scan_;
    }
    if (wake_at != Clock::time_point::max()) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(wake_at - Clock::now()).count();
      timeout_ms = static_cast<int>(std::clamp<long long>(left + 1, 0, 10000));
    }
    pollfd fds[2] = {{wake_[0], POLLIN, 0}, {master_, POLLIN, 0}};
    const int n = ::poll(fds, plugged_ ? 2 : 1, timeout_ms);
    if (n <= 0) {
      continue;
    }
    if ((fds[0].revents & POLLIN) != 0) {
      while (::read(wake_[0], buf.data(), buf.size()) > 0) {
      }
      std::function<void()> fn;
      std::uint64_t ticket = 0;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        fn.swap(pending_);
        ticket = posted_;
      }
      if (fn) {
        fn();
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        done_ = ticket;
      }
      done_cv_.notify_all();
    }
    if (plugged_ && (fds[1].revents & POLLIN) != 0) {
      const ssize_t got = ::read(master_, buf.data(), buf.size());
      if (got > 0 && Clock::now() >= stall_until) {
        input_.append(buf.data(), static_cast<std::size_t>(got));
        std::size_t lf;
        while ((lf = input_.find('\n')) != std::string::npos) {
          std::string line = input_.substr(0, lf);
          input_.erase(0, lf + 1);
          if (!line.empty() && line.back() == '\r') {
            line.pop_back();
          }
          on_command(line, Clock::now());
        }
        if (input_.size() > 1024) {
          input_.clear();  // a runaway line: the real sensor drops it too
        }
      }
    }
  }
}

void UrgEmulator::on_command(std::string_view line, Clock::time_point now) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.commands;
  }
  scip::ReplyWriter w(std::span<char>(out_.data(), out_.size()));
  if (line.empty()) {
    return;  // an empty command: the sensor ignores it
  }
  const std::size_t semi = line.find(';');
  const std::string_view cmd = line.substr(0, semi);
  const std::string_view tag = semi == std::string_view::npos ? std::string_view{} : line.substr(semi + 1);
  if (!scip2_) {
    w.echo(line);
    if (cmd == "SCIP2.0") {
      scip2_ = true;
      w.status("0");
    } else {
      w.status("E");  // SCIP 1.1 refuses SCIP 2.0 commands
    }
    w.end();
    send(std::string_view(w.written().data(), w.size()));
    return;
  }
  w.echo(line);
  const std::string_view code = cmd.substr(0, std::min<std::size_t>(cmd.size(), 2));
  if (!scip::valid_tag(tag)) {
    w.status("0F");  // our choice for a bad tag
  } else if (cmd == "SCIP2.0") {
    w.status("0E");  // already in SCIP 2.0
  } else if (cmd == "VV" || cmd == "PP" || cmd == "II") {
    w.status("00");
    if (cmd == "VV") {
      for (const auto& [k, v] : kVersion) {
        w.info(k, v);
      }
    } else if (cmd == "PP") {
      for (const auto& [k, v] : kParams) {
        w.info(k, v);
      }
    } else {
      char time_text[16];
      std::snprintf(time_text, sizeof time_text, "%06X", timestamp(now));
      w.info("MODL", "URG-04LX(Hokuyo Automatic Co.,Ltd.)");
      w.info("LASR", laser_on_ ? "ON" : "OFF");
      w.info("SCSP", "Initial(600[rpm])");
      w.info("MESM", "Measuring by Sensitive Mode");
      w.info("SBPS", "USB only");
      w.info("TIME", time_text);
      w.info("STAT", "Sensor works well.");
    }
  } else if (cmd == "BM") {
    w.status(laser_on_ ? "02" : "00");
    laser_on_ = true;
  } else if (cmd == "QT" || cmd == "RS") {
    streaming_ = false;
    laser_on_ = false;
    w.status("00");
  } else if (code == "MD" || code == "MS" || code == "GD" || code == "GS") {
    const bool continuous = code[0] == 'M';
    const std::size_t need = continuous ? 15 : 12;
    const int first = cmd.size() >= 6 ? digits(cmd.substr(2, 4)) : -1;
    const int last = cmd.size() >= 10 ? digits(cmd.substr(6, 4)) : -1;
    const int cluster = cmd.size() >= 12 ? digits(cmd.substr(10, 2)) : -1;
    const int interval = continuous && cmd.size() >= 13 ? digits(cmd.substr(12, 1)) : 0;
    const int scans = continuous && cmd.size() >= 15 ? digits(cmd.substr(13, 2)) : 0;
    std::string_view status = "00";
    if (cmd.size() != need) {
      status = "0C";  // our choice: wrong length
    } else if (first < 0) {
      status = "01";
    } else if (last < 0) {
      status = "02";
    } else if (cluster < 0) {
      status = "03";
    } else if (last > 768) {
      status = "04";
    } else if (last < first) {
      status = "05";
    } else if (interval < 0) {
      status = "06";
    } else if (scans < 0) {
      status = "07";
    }
    if (status != "00") {
      w.status(status);
      w.end();
      send(std::string_view(w.written().data(), w.size()));
      return;
    }
    md_first_ = first;
    md_last_ = last;
    md_cluster_ = std::max(cluster, 1);
    md_three_char_ = code[1] == 'D';
    if (continuous) {
      md_echo_base_ = std::string(cmd.substr(0, 13));
      md_tag_ = std::string(tag);
      md_interval_ = interval;
      md_forever_ = scans == 0;
      md_remaining_ = scans;
      md_skip_ = 0;
      laser_on_ = true;
      streaming_ = true;
      next_scan_ = now + params_.scan_period;
      w.status("00");
    } else {
      if (!laser_on_) {
        w.status("10");  // our choice: laser off, send BM first
      } else {
        w.end();  // placeholder, replaced below
        send_scan(now, true);
        return;
      }
    }
  } else {
    w.status("0E");  // our choice: unknown command
  }
  w.end();
  send(std::string_view(w.written().data(), w.size()));
}

void UrgEmulator::send_scan(Clock::time_point now, bool single) {
  if (!single && md_skip_ > 0) {
    --md_skip_;
    return;
  }
  if (!single) {
    md_skip_ = md_interval_;
  }
  int corrupt = 0;
  int repeat = 0;
  int malfunction = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!single) {
      if (corrupt_ > 0) {
        --corrupt_;
        corrupt = 1;
      }
      if (repeat_ > 0) {
        --repeat_;
        repeat = 1;
      }
      malfunction = malfunction_code_;
      malfunction_code_ = 0;
    }
  }
  scip::ReplyWriter w(std::span<char>(out_.data(), out_.size()));
  std::string echo;
  if (single) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "G%c%04d%04d%02d", md_three_char_ ? 'D' : 'S', md_first_, md_last_,
                  md_cluster_);
    echo = buf;
  } else {
    const int remaining = md_forever_ ? 0 : std::max(md_remaining_ - 1, 0);
    echo = md_echo_base_ + two_digit(remaining);
    if (!md_tag_.empty()) {
      echo += ";" + md_tag_;
    }
  }
  w.echo(echo);
  if (malfunction != 0) {
    w.status(two_digit(malfunction));
    w.end();
    streaming_ = false;
    laser_on_ = false;
    send(std::string_view(w.written().data(), w.size()));
    return;
  }
  w.status(single ? "00" : "99");
  const std::uint32_t ts = repeat != 0 ? last_ts_ : timestamp(now);
  last_ts_ = ts;
  w.timestamp(ts);
  std::array<std::uint32_t, kSteps> steps{};
  if (scene_) {
    scene_(ts, steps);
  }
  std::vector<std::uint32_t> values;
  values.reserve(kSteps);
  const std::uint32_t max_value = md_three_char_ ? (1U << 18U) - 1U : (1U << 12U) - 1U;
  for (int s = md_first_; s <= md_last_; s += md_cluster_) {
    // A cluster reports its shortest distance; error codes only when every step of it failed.
    std::uint32_t best = 0;
    bool have_distance = false;
    std::uint32_t code = 0;
    for (int k = s; k < std::min(s + md_cluster_, md_last_ + 1); ++k) {
      const std::uint32_t v = std::min(steps[static_cast<std::size_t>(k)], max_value);
      if (v >= scip::kMinValidRangeMm) {
        best = have_distance ? std::min(best, v) : v;
        have_distance = true;
      } else {
        code = v;
      }
    }
    values.push_back(have_distance ? best : code);
  }
  const std::size_t data_start = w.size();
  w.data(values, md_three_char_ ? 3 : 2);
  w.end();
  if (corrupt != 0) {
    // The checksum of the first data line, just before its LF.
    char* base = w.data_begin();
    const char* lf = static_cast<const char*>(std::memchr(base + data_start, '\n', w.size() - data_start));
    if (lf != nullptr) {
      char& sum = base[lf - base - 1];
      sum = static_cast<char>(sum == 0x6F ? 0x30 : sum + 1);
    }
  }
  if (!single) {
    if (!md_forever_ && --md_remaining_ <= 0) {
      streaming_ = false;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.scans_sent;
  }
  send(std::string_view(w.written().data(), w.size()));
  if (!single && scan_sent_) {
    scan_sent_(Clock::now());
  }
}

}  // namespace robogame::rig

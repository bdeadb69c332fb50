#include "hal/urg/urg_driver.hpp"

#include <poll.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <numbers>

#include "firmware/protocol/scip/encoder.hpp"

namespace robogame::hal::urg {
namespace {

namespace scip = protocol::scip;

template <std::size_t N>
void copy_text(std::array<char, N>& dst, std::string_view src) {
  const std::size_t n = std::min(src.size(), N - 1);
  std::memcpy(dst.data(), src.data(), n);
  dst[n] = '\0';
}

// Parses an unsigned decimal info value. Returns false when missing or not a number.
bool info_number(const scip::Reply& r, std::string_view key, std::uint32_t& out) {
  const scip::InfoEntry* e = r.find_info(key);
  if (e == nullptr) {
    return false;
  }
  const std::string_view v = e->value();
  const auto res = std::from_chars(v.data(), v.data() + v.size(), out);
  return res.ec == std::errc{} && res.ptr == v.data() + v.size();
}

bool is_checksum_error(scip::ReplyError e) {
  return e == scip::ReplyError::kBadDataChecksum || e == scip::ReplyError::kBadStatusChecksum ||
         e == scip::ReplyError::kBadTimestampChecksum;
}

}  // namespace

std::string_view to_string(UrgState s) {
  switch (s) {
    case UrgState::kClosed:
      return "closed";
    case UrgState::kDraining:
      return "draining";
    case UrgState::kSwitching:
      return "switching";
    case UrgState::kVersion:
      return "version";
    case UrgState::kParams:
      return "params";
    case UrgState::kInfo:
      return "info";
    case UrgState::kStarting:
      return "starting";
    case UrgState::kStreaming:
      return "streaming";
  }
  return "unknown";
}

std::string_view to_string(UrgFault f) {
  switch (f) {
    case UrgFault::kNone:
      return "none";
    case UrgFault::kOpenFailed:
      return "open_failed";
    case UrgFault::kHangup:
      return "hangup";
    case UrgFault::kIoError:
      return "io_error";
    case UrgFault::kTimeout:
      return "timeout";
    case UrgFault::kNoisyDrain:
      return "noisy_drain";
    case UrgFault::kRefused:
      return "refused";
    case UrgFault::kSensorFault:
      return "sensor_fault";
    case UrgFault::kRepeatedTimestamp:
      return "repeated_timestamp";
    case UrgFault::kTooManyErrors:
      return "too_many_errors";
  }
  return "unknown";
}

UrgDriver::UrgDriver(UrgParams params) : params_(std::move(params)), backoff_(params_.backoff_initial) {}

void UrgDriver::close() {
  if (port_.is_open()) {
    send("QT");
    port_.close();
    ++counters_.closes;
  }
  state_ = UrgState::kClosed;
  have_scan_ = false;
}

PollResult UrgDriver::poll(core::TimePoint now, short revents) {
  ++counters_.polls;
  PollResult result;
  if (state_ == UrgState::kClosed) {
    if (now >= deadline_) {
      try_open(now);
    }
    return result;
  }
  const serial::WaitResult w = revents == kNoEvents ? port_.wait(0) : serial::SerialPort::classify(revents);
  if (w == serial::WaitResult::kHangup) {
    ++counters_.hangups;
    fault(UrgFault::kHangup, now);
    result.status = PollStatus::kFault;
    return result;
  }
  if (w == serial::WaitResult::kReadable && !read_input(now, result)) {
    if (result.status != PollStatus::kScan) {
      result.status = PollStatus::kFault;
    }
    return result;
  }
  on_timer(now);
  if (state_ == UrgState::kClosed && result.status != PollStatus::kScan) {
    result.status = PollStatus::kFault;
  }
  return result;
}

bool UrgDriver::open(core::TimePoint now) {
  if (state_ == UrgState::kClosed) {
    try_open(now);
  }
  return state_ != UrgState::kClosed;
}

void UrgDriver::try_open(core::TimePoint now) {
  ++counters_.open_attempts;
  if (port_.open(params_.device, params_.baud) != serial::SerialStatus::kOk) {
    ++counters_.open_failures;
    last_fault_ = UrgFault::kOpenFailed;
    deadline_ = now + backoff_;
    backoff_ = std::min(backoff_ * 2, params_.backoff_max);
    return;
  }
  decoder_.reset();
  unwrap_.reset();
  clock_.reset();
  have_last_ts_ = false;
  have_scan_ = false;
  consecutive_errors_ = 0;
  repeated_ts_ = 0;
  info_ = SensorInfo{};
  // A bare LF ends whatever half command the sensor holds; QT stops a sensor that is still streaming.
  constexpr std::string_view kWake = "\nQT\n";
  if (port_.write(std::span<const char>(kWake.data(), kWake.size())) != serial::SerialStatus::kOk) {
    ++counters_.io_errors;
    fault(UrgFault::kIoError, now);
    return;
  }
  drain_started_ = now;
  last_scan_rx_ = now;  // reused as "last byte seen" while draining
  enter(UrgState::kDraining, now + params_.drain_quiet);
}

void UrgDriver::fault(UrgFault f, core::TimePoint now) {
  last_fault_ = f;
  if (port_.is_open()) {
    port_.close();
    ++counters_.closes;
  }
  state_ = UrgState::kClosed;
  have_scan_ = false;
  deadline_ = now + backoff_;
  backoff_ = std::min(backoff_ * 2, params_.backoff_max);
}

bool UrgDriver::send(std::string_view command) {
  std::array<char, 40> buf{};
  const std::size_t n = scip::encode_command(command, "", buf);
  return n != 0 && port_.write(std::span<const char>(buf.data(), n)) == serial::SerialStatus::kOk;
}

void UrgDriver::enter(UrgState s, core::TimePoint deadline) {
  state_ = s;
  deadline_ = deadline;
}

bool UrgDriver::read_input(core::TimePoint now, PollResult& result) {
  // One read normally empties the kernel buffer; a full buffer means more is waiting.
  for (int round = 0; round < 4; ++round) {
    ++counters_.reads;
    const auto r = port_.read_available(rx_);
    if (r.status != serial::SerialStatus::kOk) {
      ++counters_.io_errors;
      fault(UrgFault::kIoError, now);
      return false;
    }
    if (r.bytes == 0) {
      break;
    }
    counters_.bytes += r.bytes;
    if (state_ == UrgState::kDraining) {
      last_scan_rx_ = now;
      deadline_ = std::min(now + params_.drain_quiet, drain_started_ + params_.drain_max);
    } else {
      std::span<const std::uint8_t> rest(rx_.data(), r.bytes);
      while (!rest.empty()) {
        const auto f = decoder_.feed(rest);
        rest = rest.subspan(f.consumed);
        if (f.reply_ready) {
          on_reply(decoder_.reply(), now, result);
          if (state_ == UrgState::kClosed) {
            return false;
          }
        }
      }
    }
    if (r.bytes < rx_.size()) {
      break;
    }
  }
  return true;
}

void UrgDriver::on_timer(core::TimePoint now) {
  if (state_ == UrgState::kClosed || now < deadline_) {
    return;
  }
  if (state_ == UrgState::kDraining) {
    if (now - last_scan_rx_ < params_.drain_quiet) {
      fault(UrgFault::kNoisyDrain, now);
      return;
    }
    decoder_.reset();
    if (!send("SCIP2.0")) {
      ++counters_.io_errors;
      fault(UrgFault::kIoError, now);
      return;
    }
    enter(UrgState::kSwitching, now + params_.reply_timeout);
    return;
  }
  ++counters_.timeouts;
  fault(UrgFault::kTimeout, now);
}

bool UrgDriver::take_params(const scip::Reply& r) {
  SensorInfo& i = info_;
  const bool ok = info_number(r, "DMIN", i.dmin_mm) && info_number(r, "DMAX", i.dmax_mm) &&
                  info_number(r, "ARES", i.ares) && info_number(r, "AMIN", i.amin) &&
                  info_number(r, "AMAX", i.amax) && info_number(r, "AFRT", i.afrt) &&
                  info_number(r, "SCAN", i.scan_rpm);
  i.valid = ok && i.ares > 0 && i.amin <= i.amax && i.amax <= 9999 && i.dmin_mm < i.dmax_mm &&
            i.scan_rpm > 0 &&
            (i.amax - i.amin) / std::max<std::uint32_t>(params_.cluster, 1) < core::kMaxBeams;
  return i.valid;
}

void UrgDriver::on_reply(const scip::Reply& r, core::TimePoint now, PollResult& result) {
  counters_.info_warnings += r.info_warnings;
  const std::string_view cmd = r.command();
  const bool success = r.ok() && scip::is_success(r.status_class);
  switch (state_) {
    case UrgState::kSwitching:
      if (r.echo().substr(0, 7) == "SCIP2.0") {
        // "0" from SCIP 1.1, "00" or an "already in 2.0" code from SCIP 2.0: all mean we are in 2.0 now.
        if (!send("VV")) {
          fault(UrgFault::kIoError, now);
          return;
        }
        enter(UrgState::kVersion, now + params_.reply_timeout);
      }
      return;
    case UrgState::kVersion:
      if (cmd != "VV") {
        return;
      }
      if (!success) {
        fault(UrgFault::kRefused, now);
        return;
      }
      if (const auto* e = r.find_info("PROD")) {
        copy_text(info_.product, e->value());
      }
      if (const auto* e = r.find_info("FIRM")) {
        copy_text(info_.firmware, e->value());
      }
      if (const auto* e = r.find_info("SERI")) {
        copy_text(info_.serial, e->value());
      }
      if (!send("PP")) {
        fault(UrgFault::kIoError, now);
        return;
      }
      enter(UrgState::kParams, now + params_.reply_timeout);
      return;
    case UrgState::kParams:
      if (cmd != "PP") {
        return;
      }
      if (!success || !take_params(r)) {
        fault(UrgFault::kRefused, now);
        return;
      }
      if (!send("II")) {
        fault(UrgFault::kIoError, now);
        return;
      }
      enter(UrgState::kInfo, now + params_.reply_timeout);
      return;
    case UrgState::kInfo: {
      if (cmd != "II") {
        return;
      }
      scip::ScanCommand md;
      md.first = static_cast<std::uint16_t>(info_.amin);
      md.last = static_cast<std::uint16_t>(info_.amax);
      md.cluster = params_.cluster;
      md.interval = params_.scan_interval;
      md.scans = 0;
      std::array<char, 40> buf{};
      const std::size_t n = scip::encode_scan_command(md, "", buf);
      if (n == 0 || port_.write(std::span<const char>(buf.data(), n)) != serial::SerialStatus::kOk) {
        fault(UrgFault::kIoError, now);
        return;
      }
      enter(UrgState::kStarting, now + params_.reply_timeout);
      return;
    }
    case UrgState::kStarting:
      if (cmd != "MD") {
        return;
      }
      if (r.is_scan()) {
        start_streaming(now);
        on_scan(r, now, result);
      } else if (success) {
        start_streaming(now);
      } else {
        fault(UrgFault::kRefused, now);
      }
      return;
    case UrgState::kStreaming:
      if (!r.ok()) {
        if (is_checksum_error(r.error)) {
          ++counters_.checksum_errors;
        } else {
          ++counters_.malformed;
        }
        if (++consecutive_errors_ > params_.max_consecutive_errors) {
          fault(UrgFault::kTooManyErrors, now);
        }
        return;
      }
      if (cmd != "MD") {
        return;
      }
      switch (r.status_class) {
        case scip::StatusClass::kScanData:
          if (r.is_scan()) {
            on_scan(r, now, result);
          }
          return;
        case scip::StatusClass::kStopped:
        case scip::StatusClass::kHardwareFault:
          ++counters_.sensor_faults;
          fault(UrgFault::kSensorFault, now);
          return;
        case scip::StatusClass::kResumed:
          ++counters_.resumed;
          return;
        default:
          return;
      }
    case UrgState::kClosed:
    case UrgState::kDraining:
      return;
  }
}

void UrgDriver::start_streaming(core::TimePoint now) {
  backoff_ = params_.backoff_initial;
  ++counters_.connects;
  // The first scan may take a full rotation plus the reply time.
  enter(UrgState::kStreaming, now + params_.scan_timeout + params_.reply_timeout);
}

void UrgDriver::on_scan(const scip::Reply& r, core::TimePoint now, PollResult& result) {
  if (have_last_ts_ && r.timestamp == last_ts_) {
    ++counters_.repeated_timestamps;
    if (++repeated_ts_ >= params_.max_repeated_timestamps) {
      fault(UrgFault::kRepeatedTimestamp, now);
    }
    return;
  }
  repeated_ts_ = 0;
  consecutive_errors_ = 0;
  have_last_ts_ = true;
  last_ts_ = r.timestamp;
  const std::int64_t sensor_ms = unwrap_.unwrap(r.timestamp);
  clock_.add(sensor_ms, now);

  const SensorInfo& i = info_;
  const double rad_per_step = 2.0 * std::numbers::pi / static_cast<double>(i.ares);
  const double cluster = r.scan.cluster;
  const double first = r.scan.valid ? r.scan.first : i.amin;
  const double last = r.scan.valid ? r.scan.last : i.amax;
  scan_.angle_min = (first + (cluster - 1.0) / 2.0 - static_cast<double>(i.afrt)) * rad_per_step;
  scan_.angle_increment = cluster * rad_per_step;
  scan_.range_min = static_cast<float>(i.dmin_mm) * 0.001F;
  scan_.range_max = static_cast<float>(i.dmax_mm) * 0.001F;
  // Sensor time counts from the start of the rotation (our assumption): the middle step is later by its
  // share of one revolution.
  const double rev_s = 60.0 / static_cast<double>(i.scan_rpm);
  const double mid_s = (first + last) / 2.0 / static_cast<double>(i.ares) * rev_s;
  scan_.stamp = clock_.to_host(sensor_ms) + core::from_seconds(mid_s);
  const std::size_t n = std::min<std::size_t>(r.range_count, core::kMaxBeams);
  const std::uint32_t lo = i.dmin_mm;
  const std::uint32_t hi = i.dmax_mm;
  // Branch-free so that it vectorises: out-of-limit values (error codes included) become 0.
  const std::uint32_t* in = r.ranges_mm.data();
  float* out = scan_.ranges.data();
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t mm = in[k];
    const float keep = (mm - lo <= hi - lo) ? 0.001F : 0.0F;
    out[k] = static_cast<float>(mm) * keep;
  }
  scan_.count = static_cast<std::uint16_t>(n);

  last_scan_rx_ = now;
  have_scan_ = true;
  ++counters_.scans;
  deadline_ = now + params_.scan_timeout;
  result.status = PollStatus::kScan;
  result.scan = &scan_;
}

}  // namespace robogame::hal::urg

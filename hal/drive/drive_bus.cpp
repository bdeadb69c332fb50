#include "hal/drive/drive_bus.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace robogame::hal::drive {

using protocol::CanFrame;
using namespace protocol::cia301;
using namespace protocol::cia402;

const char* drive_phase_name(DrivePhase phase) {
  switch (phase) {
    case DrivePhase::kWaitBoot:
      return "wait for boot-up";
    case DrivePhase::kConfigure:
      return "configure";
    case DrivePhase::kStarting:
      return "NMT start";
    case DrivePhase::kEnabling:
      return "enable";
    case DrivePhase::kEnabled:
      return "enabled";
    case DrivePhase::kFailed:
      return "failed";
  }
  return "unknown";
}

const char* fault_cause_names(std::uint32_t causes, char* out, std::size_t size) {
  static constexpr struct {
    std::uint32_t bit;
    const char* name;
  } kNames[] = {
      {kFaultHeartbeatStale, "heartbeat stale"},
      {kFaultEmcy, "EMCY"},
      {kFaultDriveFault, "drive fault"},
      {kFaultLeftOperation, "left operation"},
      {kFaultBusOff, "bus-off"},
      {kFaultTransport, "transport failure"},
  };
  std::size_t used = 0;
  if (size == 0) {
    return out;
  }
  out[0] = '\0';
  for (const auto& n : kNames) {
    if ((causes & n.bit) != 0 && used < size) {
      const int w = std::snprintf(out + used, size - used, "%s%s", used == 0 ? "" : ", ", n.name);
      used += w > 0 ? static_cast<std::size_t>(w) : 0;
    }
  }
  if (used == 0) {
    std::snprintf(out, size, "none");
  }
  return out;
}

DriveBus::DriveBus(const DriveParams& params, can::CanTransport& transport)
    : params_(params), transport_(transport) {
  for (std::size_t i = 0; i < kDrives; ++i) {
    drives_[i].report.node = params_.node_ids[i];
    build_steps(drives_[i]);
  }
}

std::vector<can::CanFilter> DriveBus::receive_filters(const DriveParams& params) {
  std::vector<can::CanFilter> filters;
  for (std::uint8_t node : params.node_ids) {
    for (std::uint32_t base : {kEmcyBase, kTpdo1Base, kTpdo2Base, kSdoReplyBase, kHeartbeatBase}) {
      filters.push_back({base + node, CAN_SFF_MASK});
    }
  }
  return filters;
}

void DriveBus::build_steps(Drive& d) const {
  const std::uint8_t n = d.report.node;
  auto add = [&d](bool check, std::uint16_t index, std::uint8_t sub, std::uint8_t size, std::uint32_t value) {
    (void)d.steps.push_back(SdoStep{check, index, sub, size, value});  // kMaxSteps covers the longest list
  };
  auto download = [&add](std::uint16_t index, std::uint8_t sub, std::uint8_t size, std::uint32_t value) {
    add(false, index, sub, size, value);
  };
  download(object::kModesOfOperation, 0, 1, static_cast<std::uint8_t>(kProfileVelocityMode));
  download(object::kProfileAcceleration, 0, 4, params_.profile_acceleration);
  download(object::kProfileDeceleration, 0, 4, params_.profile_deceleration);
  download(object::kQuickStopDeceleration, 0, 4, params_.quick_stop_deceleration);
  download(object::kQuickStopOption, 0, 2, static_cast<std::uint16_t>(params_.quick_stop_option));
  download(object::kAbortConnectionOption, 0, 2, static_cast<std::uint16_t>(params_.abort_connection_option));
  download(object::kProducerHeartbeatTime, 0, 2, params_.drive_heartbeat_ms);
  download(object::kConsumerHeartbeatTime, 1, 4,
           (std::uint32_t{params_.master_node_id} << 16) | params_.drive_consumer_ms);

  struct Pdo {
    std::uint16_t communication;
    std::uint16_t mapping;
    std::uint32_t cob_id;
    std::uint8_t transmission;
    std::uint32_t entries[2];
    std::uint8_t count;
  };
  const Pdo rpdo1{object::kRpdo1Communication,
                  object::kRpdo1Mapping,
                  kRpdo1Base + n,
                  kTransmissionEvent,
                  {mapping_entry(object::kControlword, 0, 16), mapping_entry(object::kTargetVelocity, 0, 32)},
                  2};
  const Pdo tpdo1{object::kTpdo1Communication,
                  object::kTpdo1Mapping,
                  kTpdo1Base + n,
                  kTransmissionEverySync,
                  {mapping_entry(object::kStatusword, 0, 16), mapping_entry(object::kVelocityActual, 0, 32)},
                  2};
  const Pdo tpdo2{object::kTpdo2Communication,
                  object::kTpdo2Mapping,
                  kTpdo2Base + n,
                  kTransmissionEverySync,
                  {mapping_entry(object::kPositionActual, 0, 32), 0},
                  1};
  for (const Pdo* p : {&rpdo1, &tpdo1, &tpdo2}) {
    if (p == &tpdo2 && !params_.map_position) {
      download(p->communication, 1, 4, kPdoInvalid | p->cob_id);  // not used: switch it off
      continue;
    }
    if (params_.mapping == MappingMode::kConfigure) {
      // CiA 301 remapping: invalidate the PDO, clear the count, write the entries, set the count, validate.
      download(p->communication, 1, 4, kPdoInvalid | p->cob_id);
      download(p->mapping, 0, 1, 0);
      for (std::uint8_t s = 0; s < p->count; ++s) {
        download(p->mapping, static_cast<std::uint8_t>(s + 1), 4, p->entries[s]);
      }
      download(p->mapping, 0, 1, p->count);
      download(p->communication, 2, 1, p->transmission);
      download(p->communication, 1, 4, p->cob_id);
    } else {
      add(true, p->mapping, 0, 1, p->count);
      for (std::uint8_t s = 0; s < p->count; ++s) {
        add(true, p->mapping, static_cast<std::uint8_t>(s + 1), 4, p->entries[s]);
      }
      download(p->communication, 2, 1, p->transmission);
      add(true, p->communication, 1, 4, p->cob_id);  // valid, and on the predefined COB-ID
    }
  }
}

void DriveBus::set_error(Drive* d, const char* fmt, ...) {
  std::va_list args;
  va_start(args, fmt);
  std::vsnprintf(error_, sizeof error_, fmt, args);
  va_end(args);
  if (d != nullptr) {
    std::snprintf(d->error, sizeof d->error, "%s", error_);
  }
}

void DriveBus::enter(core::TimePoint now, Drive& d, DrivePhase phase) {
  d.report.phase = phase;
  d.phase_since = now;
  if (phase == DrivePhase::kConfigure) {
    d.step = 0;
    d.sdo_outstanding = false;
    d.sdo_attempts = 0;
  } else if (phase == DrivePhase::kStarting) {
    d.start_pending = true;
  } else if (phase == DrivePhase::kWaitBoot) {
    d.boot_seen = false;
    d.reset_pending = true;
  }
}

void DriveBus::fail(core::TimePoint now, Drive& d) {
  ++counters_.bringup_failures;
  enter(now, d, DrivePhase::kFailed);
}

void DriveBus::handle_sdo_reply(core::TimePoint now, Drive& d, const SdoReply& reply) {
  if (d.report.phase != DrivePhase::kConfigure || !d.sdo_outstanding || d.step >= d.steps.size()) {
    return;  // late or unsolicited reply
  }
  const SdoStep& s = d.steps[d.step];
  if (reply.index != s.index || reply.sub != s.sub) {
    return;  // a reply to an earlier, timed-out request
  }
  d.sdo_outstanding = false;
  const unsigned node = d.report.node;
  switch (reply.kind) {
    case SdoReply::Kind::kAbort:
      ++counters_.sdo_aborts;
      set_error(&d, "drive node %u: SDO %s 0x%04X:%02X aborted with 0x%08X (%s)", node,
                s.check ? "read" : "write", s.index, s.sub, reply.abort_code,
                sdo_abort_text(reply.abort_code));
      fail(now, d);
      return;
    case SdoReply::Kind::kUnsupported:
      set_error(&d, "drive node %u: SDO 0x%04X:%02X answered with a segmented or block transfer", node,
                s.index, s.sub);
      fail(now, d);
      return;
    case SdoReply::Kind::kDownloadAck:
      if (s.check) {
        set_error(&d, "drive node %u: SDO read 0x%04X:%02X answered as a write", node, s.index, s.sub);
        fail(now, d);
        return;
      }
      break;
    case SdoReply::Kind::kUploadData: {
      const std::uint32_t mask = s.size >= 4 ? 0xFFFFFFFFU : (1U << (8 * s.size)) - 1;
      if (!s.check || (reply.value & mask) != (s.value & mask)) {
        set_error(&d, "drive node %u: mapping check 0x%04X:%02X reads 0x%08X, expected 0x%08X", node, s.index,
                  s.sub, reply.value, s.value);
        fail(now, d);
        return;
      }
      break;
    }
  }
  ++d.step;
  d.sdo_attempts = 0;
  if (d.step >= d.steps.size()) {
    enter(now, d, DrivePhase::kStarting);
  }
}

void DriveBus::handle_frame(core::TimePoint now, const CanFrame& frame) {
  for (Drive& d : drives_) {
    const std::uint8_t node = d.report.node;
    if (frame.id == kHeartbeatBase + node) {
      const auto hb = decode_heartbeat(frame);
      if (!hb) {
        return;
      }
      d.report.heartbeat_seen = true;
      d.report.last_heartbeat = now;
      d.report.nmt = hb->state;
      if (hb->state == NmtState::kBootUp) {
        d.boot_seen = true;
        if (d.report.phase != DrivePhase::kWaitBoot) {
          d.rebooted = true;
          d.tick_causes |= kFaultLeftOperation;
        }
      }
      return;
    }
    if (frame.id == kEmcyBase + node) {
      if (const auto e = decode_emcy(frame); e && e->error_code != 0) {
        ++counters_.emcy;
        d.report.last_emcy_code = e->error_code;
        d.tick_causes |= kFaultEmcy;
      }
      return;
    }
    if (frame.id == kTpdo1Base + node) {
      if (const auto t = decode_tpdo1(node, frame)) {
        d.report.tpdo_seen = true;
        d.report.last_tpdo = now;
        d.report.statusword = t->statusword;
        d.report.state = decode_statusword(t->statusword);
        d.report.velocity_rpm = static_cast<double>(t->velocity_actual) / params_.units_per_rpm;
      }
      return;
    }
    if (frame.id == kTpdo2Base + node) {
      if (const auto t = decode_tpdo2(node, frame)) {
        d.report.position_counts = t->position_actual;
        d.report.position_seen = true;
      }
      return;
    }
    if (frame.id == kSdoReplyBase + node) {
      if (const auto r = decode_sdo_reply(frame)) {
        handle_sdo_reply(now, d, *r);
      }
      return;
    }
  }
}

void DriveBus::advance_drive(core::TimePoint now, Drive& d) {
  const unsigned node = d.report.node;
  const core::Duration in_phase = now - d.phase_since;
  switch (d.report.phase) {
    case DrivePhase::kWaitBoot:
      if (d.boot_seen) {
        d.rebooted = false;
        enter(now, d, DrivePhase::kConfigure);
      } else if (in_phase > params_.boot_timeout) {
        ++counters_.boot_timeouts;
        set_error(&d,
                  "drive node %u: no boot-up message (COB-ID 0x%03X) within %.1f s of NMT reset node; is it "
                  "powered, on the bus and set to node id %u?",
                  node, kHeartbeatBase + node, core::to_seconds(params_.boot_timeout), node);
        enter(now, d, DrivePhase::kWaitBoot);  // reset again and keep waiting
      }
      break;
    case DrivePhase::kConfigure:
      if (d.sdo_outstanding && now - d.sdo_sent > params_.sdo_timeout) {
        d.sdo_outstanding = false;
        ++counters_.sdo_timeouts;
        if (d.sdo_attempts >= params_.sdo_attempts) {
          const SdoStep& s = d.steps[d.step];
          set_error(&d, "drive node %u: no SDO reply (COB-ID 0x%03X) for 0x%04X:%02X after %u attempts", node,
                    kSdoReplyBase + node, s.index, s.sub, d.sdo_attempts);
          fail(now, d);
        }
      }
      break;
    case DrivePhase::kStarting:
      if (d.report.nmt == NmtState::kOperational) {
        enter(now, d, DrivePhase::kEnabling);
      } else if (in_phase > params_.enable_timeout) {
        set_error(&d, "drive node %u: still not operational %.1f s after NMT start", node,
                  core::to_seconds(params_.enable_timeout));
        fail(now, d);
      }
      break;
    case DrivePhase::kEnabling:
      // Enabled once a TPDO1 sent during this phase says so (not one left over from before it).
      if (d.report.tpdo_seen && d.report.state == DriveState::kOperationEnabled &&
          d.report.last_tpdo >= d.phase_since) {
        enter(now, d, DrivePhase::kEnabled);
      } else if (in_phase > params_.enable_timeout) {
        set_error(
            &d,
            "drive node %u: not operation enabled %.1f s into the enable sequence (statusword 0x%04X: %s)",
            node, core::to_seconds(params_.enable_timeout), d.report.statusword,
            d.report.tpdo_seen ? drive_state_name(d.report.state) : "no TPDO1 received");
        fail(now, d);
      }
      break;
    case DrivePhase::kEnabled:
      break;
    case DrivePhase::kFailed:
      if (in_phase > params_.retry_delay) {
        enter(now, d, DrivePhase::kWaitBoot);
      }
      break;
  }
}

std::uint32_t DriveBus::running_causes(core::TimePoint now, Drive& d) const {
  std::uint32_t causes = d.tick_causes;
  if (!d.report.heartbeat_seen || core::age(now, d.report.last_heartbeat) > params_.heartbeat_timeout) {
    causes |= kFaultHeartbeatStale;
  }
  if (d.report.state == DriveState::kFault || d.report.state == DriveState::kFaultReactionActive) {
    causes |= kFaultDriveFault;
  } else if (d.report.state != DriveState::kOperationEnabled) {
    causes |= kFaultLeftOperation;
  }
  if (d.report.nmt != NmtState::kOperational) {
    causes |= kFaultLeftOperation;
  }
  return causes;
}

std::uint32_t DriveBus::persisting_causes(core::TimePoint now, const Drive& d) const {
  // While stopped, only what keeps the drive from being brought up again counts: silence and new EMCYs.
  std::uint32_t causes = d.tick_causes & kFaultEmcy;
  // A drive that announced a reboot is alive even without heartbeats: its producer time is back at the
  // default (often 0) until the bring-up configures it again.
  if (!d.rebooted &&
      (!d.report.heartbeat_seen || core::age(now, d.report.last_heartbeat) > params_.heartbeat_timeout)) {
    causes |= kFaultHeartbeatStale;
  }
  return causes;
}

void DriveBus::begin_stop(core::TimePoint now, std::uint32_t causes) {
  ++counters_.faults;
  bus_phase_ = BusPhase::kStopping;
  stop_causes_ = causes;
  last_cause_at_ = now;
  char names[96];
  const Drive* first = nullptr;
  for (Drive& d : drives_) {
    d.report.causes = d.tick_causes;
    if (first == nullptr && d.tick_causes != 0) {
      first = &d;
    }
  }
  if (first != nullptr) {
    set_error(nullptr, "drive node %u: %s (EMCY 0x%04X, statusword 0x%04X): all drives quick-stopped",
              first->report.node, fault_cause_names(first->tick_causes, names, sizeof names),
              first->report.last_emcy_code, first->report.statusword);
  } else {
    set_error(nullptr, "CAN bus: %s (%s): all drives quick-stopped",
              fault_cause_names(causes, names, sizeof names), can::bus_state_name(transport_.bus_state()));
  }
}

void DriveBus::begin_recovery(core::TimePoint now) {
  bus_phase_ = BusPhase::kBringUp;
  recovering_ = true;
  for (Drive& d : drives_) {
    if (d.rebooted || d.report.nmt == NmtState::kBootUp || d.report.nmt == NmtState::kPreOperational) {
      // Its configuration is gone (or never was): the full bring-up, from a fresh reset.
      d.rebooted = false;
      enter(now, d, DrivePhase::kWaitBoot);
    } else if (d.report.nmt == NmtState::kStopped) {
      enter(now, d, DrivePhase::kStarting);
    } else if (d.report.phase == DrivePhase::kEnabled || d.report.phase == DrivePhase::kEnabling) {
      enter(now, d, DrivePhase::kEnabling);  // fault reset and re-enable by the CiA 402 sequence
    } else {
      enter(now, d, d.report.phase);  // carry on where it was, with a fresh timeout
    }
  }
}

void DriveBus::read(core::TimePoint now) {
  if (!started_) {
    started_ = true;
    for (Drive& d : drives_) {
      enter(now, d, DrivePhase::kWaitBoot);
    }
  }
  for (Drive& d : drives_) {
    d.tick_causes = 0;
  }
  bus_tick_causes_ = 0;
  core::FixedVector<CanFrame, 64> rx;
  // Up to a few batches: a burst (bring-up, a reconnect) larger than one batch is still taken in this tick.
  for (int batch = 0; batch < 4; ++batch) {
    rx.clear();
    const can::IoStatus st = transport_.read(now, rx);
    if (st == can::IoStatus::kClosed || st == can::IoStatus::kError) {
      bus_tick_causes_ |= kFaultTransport;
    }
    for (const CanFrame& f : rx) {
      handle_frame(now, f);
    }
    if (!rx.full()) {
      break;
    }
  }
  if (transport_.bus_state() == can::BusState::kBusOff) {
    bus_tick_causes_ |= kFaultBusOff;
  }

  switch (bus_phase_) {
    case BusPhase::kRunning: {
      std::uint32_t causes = bus_tick_causes_;
      for (Drive& d : drives_) {
        d.tick_causes = running_causes(now, d);
        causes |= d.tick_causes;
      }
      if (causes != 0) {
        begin_stop(now, causes);
      }
      break;
    }
    case BusPhase::kStopping: {
      std::uint32_t causes = bus_tick_causes_;
      for (Drive& d : drives_) {
        causes |= persisting_causes(now, d);
      }
      if (causes != 0) {
        last_cause_at_ = now;
        stop_causes_ |= causes;
      } else if (now - last_cause_at_ >= params_.recovery_hold) {
        begin_recovery(now);
      }
      break;
    }
    case BusPhase::kBringUp: {
      std::uint32_t causes = bus_tick_causes_;
      for (Drive& d : drives_) {
        // A drive already enabled that then stops answering is a fault even before the others are ready.
        if (d.report.phase == DrivePhase::kEnabled) {
          d.tick_causes = running_causes(now, d);
        }
        causes |= d.tick_causes & (recovering_ || d.report.phase == DrivePhase::kEnabled ? ~0U : kFaultNone);
      }
      if (causes != 0) {
        begin_stop(now, causes);
        break;
      }
      for (Drive& d : drives_) {
        advance_drive(now, d);
      }
      bool all_enabled = true;
      for (const Drive& d : drives_) {
        all_enabled = all_enabled && d.report.phase == DrivePhase::kEnabled;
      }
      if (all_enabled) {
        bus_phase_ = BusPhase::kRunning;
        if (recovering_) {
          ++counters_.recoveries;
          recovering_ = false;
        }
        stop_causes_ = kFaultNone;
      }
      break;
    }
  }
}

void DriveBus::send(core::TimePoint now, const CanFrame& frame) {
  const can::IoStatus st = transport_.write(now, frame);
  if (st != can::IoStatus::kOk) {
    ++counters_.tx_failures;
  }
}

std::int32_t DriveBus::target_units(double rpm) {
  const double limit = params_.max_motor_rpm;
  if (rpm > limit || rpm < -limit) {
    ++counters_.clamped_setpoints;
    rpm = rpm > 0 ? limit : -limit;
  }
  return static_cast<std::int32_t>(std::lround(rpm * params_.units_per_rpm));
}

void DriveBus::write(core::TimePoint now, const std::array<double, kDrives>& motor_rpm) {
  // NMT first, so that a drive reset or started on this tick sees the rest in its new state.
  for (Drive& d : drives_) {
    if (d.reset_pending) {
      send(now, encode_nmt(NmtCommand::kResetNode, d.report.node));
      d.reset_pending = false;
      d.report.tpdo_seen = false;
      d.report.heartbeat_seen = false;
      d.report.nmt = NmtState::kBootUp;
    }
    if (d.start_pending) {
      send(now, encode_nmt(NmtCommand::kStart, d.report.node));
      d.start_pending = false;
    }
  }
  for (Drive& d : drives_) {
    if (d.report.phase == DrivePhase::kConfigure && !d.sdo_outstanding && d.step < d.steps.size()) {
      const SdoStep& s = d.steps[d.step];
      send(now, s.check ? encode_sdo_upload_request(d.report.node, s.index, s.sub)
                        : encode_sdo_download(d.report.node, s.index, s.sub, s.value, s.size));
      d.sdo_outstanding = true;
      d.sdo_sent = now;
      ++d.sdo_attempts;
    }
  }

  bool setpoints_ok = true;
  for (double v : motor_rpm) {
    setpoints_ok = setpoints_ok && std::isfinite(v);
  }
  if (!setpoints_ok && bus_phase_ == BusPhase::kRunning) {
    ++counters_.bad_setpoints;
  }
  bool any_operational = false;
  for (std::size_t i = 0; i < kDrives; ++i) {
    Drive& d = drives_[i];
    const bool powered_phase =
        d.report.phase == DrivePhase::kEnabling || d.report.phase == DrivePhase::kEnabled;
    const bool operational = d.report.nmt == NmtState::kOperational;
    any_operational = any_operational || operational;
    Rpdo1 pdo;
    if (bus_phase_ == BusPhase::kStopping) {
      if (!operational) {
        continue;
      }
      pdo.controlword = controlword::kQuickStop;
    } else if (bus_phase_ == BusPhase::kRunning) {
      pdo.controlword = controlword::kEnableOperation;
      pdo.target_velocity = setpoints_ok ? target_units(motor_rpm[i]) : 0;
    } else if (powered_phase && operational) {
      pdo.controlword = controlword_toward_enabled(d.report.tpdo_seen ? d.report.state : DriveState::kUnknown,
                                                   d.controlword);
    } else {
      continue;
    }
    send(now, encode_rpdo1(d.report.node, pdo));
    d.controlword = pdo.controlword;
  }
  if (any_operational) {
    send(now, encode_sync());
  }
  if (!master_heartbeat_sent_ ||
      now - last_master_heartbeat_ >= std::chrono::milliseconds(params_.master_heartbeat_ms)) {
    send(now, encode_heartbeat(params_.master_node_id, NmtState::kOperational));
    last_master_heartbeat_ = now;
    master_heartbeat_sent_ = true;
  }
}

bool DriveBus::disable_step(core::TimePoint now) {
  if (disable_cycles_ >= 2) {
    return true;
  }
  // "disable operation" is 0x0007, the same word as "switch on" (CiA 402 device control commands).
  const std::uint16_t cw = disable_cycles_ == 0 ? controlword::kSwitchOn : controlword::kShutdown;
  for (Drive& d : drives_) {
    send(now, encode_rpdo1(d.report.node, Rpdo1{cw, 0}));
    d.controlword = cw;
  }
  send(now, encode_sync());
  ++disable_cycles_;
  return disable_cycles_ >= 2;
}

bool DriveBus::stop_step(core::TimePoint now, core::Duration ramp_limit) {
  if (stop_phase_ == StopPhase::kIdle) {
    stop_started_ = now;
    stop_phase_ = running() ? StopPhase::kRamp : StopPhase::kDone;
  }
  if (stop_phase_ == StopPhase::kRamp) {
    read(now);
    if (!running()) {
      stop_phase_ = StopPhase::kDone;  // a fault stopped the drives meanwhile: they got a quick stop
    } else {
      const bool standing = std::all_of(drives_.begin(), drives_.end(), [](const Drive& d) {
        return std::fabs(d.report.velocity_rpm) < kStandingRpm;
      });
      if (!standing && now - stop_started_ < ramp_limit) {
        write(now, std::array<double, kDrives>{});
        return false;
      }
      stop_phase_ = StopPhase::kDisable;
    }
  }
  if (stop_phase_ == StopPhase::kDisable) {
    if (!disable_step(now)) {
      return false;
    }
    stop_phase_ = StopPhase::kDone;
  }
  return true;
}

core::DeviceStatus DriveBus::status() const {
  core::DeviceStatus s;
  s.ok = bus_phase_ == BusPhase::kRunning;
  s.stamp = drives_[0].report.last_tpdo;
  for (const Drive& d : drives_) {
    if (d.report.last_tpdo < s.stamp) {
      s.stamp = d.report.last_tpdo;
    }
  }
  return s;
}

WheelFeedback DriveBus::feedback() const {
  WheelFeedback f;
  const core::DeviceStatus s = status();
  f.valid = s.ok;
  f.stamp = s.stamp;
  f.positions_valid = params_.map_position;
  for (std::size_t i = 0; i < kDrives; ++i) {
    f.motor_rpm[i] = drives_[i].report.velocity_rpm;
    f.position_counts[i] = drives_[i].report.position_counts;
    f.positions_valid = f.positions_valid && drives_[i].report.position_seen;
  }
  return f;
}

}  // namespace robogame::hal::drive

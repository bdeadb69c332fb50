#include "app/robogame-rig/emulators/drives/emulated_drive.hpp"

#include <cmath>

namespace robogame::rig {

using protocol::CanFrame;
using namespace protocol::cia301;
using namespace protocol::cia402;

namespace {

constexpr std::uint32_t kDeviceTypeCia402 = 0x00020192;  // profile 402, servo drive
constexpr std::uint16_t kEmcyHeartbeat = 0x8130;         // life guard / heartbeat error
constexpr std::uint16_t kEmcyPdoLength = 0x8210;         // PDO not processed due to length error

bool is_pdo_communication(std::uint16_t index) {
  return index == object::kRpdo1Communication || index == object::kTpdo1Communication ||
         index == object::kTpdo2Communication;
}
bool is_pdo_mapping(std::uint16_t index) {
  return index == object::kRpdo1Mapping || index == object::kTpdo1Mapping || index == object::kTpdo2Mapping;
}
std::uint16_t communication_of(std::uint16_t mapping_index) {
  return static_cast<std::uint16_t>(mapping_index - 0x200);
}
bool is_receive_pdo(std::uint16_t index) {
  return index == object::kRpdo1Communication || index == object::kRpdo1Mapping;
}

}  // namespace

EmulatedDrive::EmulatedDrive(std::uint8_t node, const EmulatedDriveParams& params)
    : node_(node), params_(params) {
  reset_objects(false);
}

void EmulatedDrive::reset_objects(bool communication_only) {
  const bool preset = params_.preset_mapping;
  const std::uint32_t rpdo1_map[2] = {mapping_entry(object::kControlword, 0, 16),
                                      preset ? mapping_entry(object::kTargetVelocity, 0, 32) : 0};
  const std::uint32_t tpdo1_map[2] = {mapping_entry(object::kStatusword, 0, 16),
                                      preset ? mapping_entry(object::kVelocityActual, 0, 32) : 0};
  const Object defaults[] = {
      {object::kDeviceType, 0, 4, false, false, kDeviceTypeCia402},
      {object::kErrorRegister, 0, 1, false, false, 0},
      {object::kConsumerHeartbeatTime, 0, 1, false, false, 1},
      {object::kConsumerHeartbeatTime, 1, 4, true, false, 0},
      {object::kProducerHeartbeatTime, 0, 2, true, false, 0},
      {object::kRpdo1Communication, 0, 1, false, false, 2},
      {object::kRpdo1Communication, 1, 4, true, false, kRpdo1Base + node_},
      {object::kRpdo1Communication, 2, 1, true, false, kTransmissionEvent},
      {object::kRpdo1Mapping, 0, 1, true, false, preset ? 2U : 1U},
      {object::kRpdo1Mapping, 1, 4, true, false, rpdo1_map[0]},
      {object::kRpdo1Mapping, 2, 4, true, false, rpdo1_map[1]},
      {object::kTpdo1Communication, 0, 1, false, false, 2},
      {object::kTpdo1Communication, 1, 4, true, false, kTpdo1Base + node_},
      {object::kTpdo1Communication, 2, 1, true, false, kTransmissionEverySync},
      {object::kTpdo2Communication, 0, 1, false, false, 2},
      {object::kTpdo2Communication, 1, 4, true, false, kTpdo2Base + node_},
      {object::kTpdo2Communication, 2, 1, true, false, kTransmissionEverySync},
      {object::kTpdo1Mapping, 0, 1, true, false, preset ? 2U : 1U},
      {object::kTpdo1Mapping, 1, 4, true, false, tpdo1_map[0]},
      {object::kTpdo1Mapping, 2, 4, true, false, tpdo1_map[1]},
      {object::kTpdo2Mapping, 0, 1, true, false, 1},
      {object::kTpdo2Mapping, 1, 4, true, false, mapping_entry(object::kPositionActual, 0, 32)},
      {object::kTpdo2Mapping, 2, 4, true, false, 0},
      {object::kAbortConnectionOption, 0, 2, true, false, 1},
      {object::kControlword, 0, 2, true, true, 0},
      {object::kStatusword, 0, 2, false, true, 0},
      {object::kQuickStopOption, 0, 2, true, false, 2},
      {object::kModesOfOperation, 0, 1, true, true, 0},
      {object::kModesOfOperationDisplay, 0, 1, false, true, 0},
      {object::kPositionActual, 0, 4, false, true, 0},
      {object::kVelocityActual, 0, 4, false, true, 0},
      {object::kProfileAcceleration, 0, 4, true, false, 1000},
      {object::kProfileDeceleration, 0, 4, true, false, 1000},
      {object::kQuickStopDeceleration, 0, 4, true, false, 5000},
      {object::kTargetVelocity, 0, 4, true, true, 0},
  };
  if (!communication_only) {
    objects_.clear();
    for (const Object& o : defaults) {
      (void)objects_.push_back(o);  // the table is smaller than kObjects (static_assert below)
    }
    static_assert(sizeof defaults / sizeof defaults[0] <= kObjects);
    controlword_ = 0;
    target_velocity_ = 0;
    return;
  }
  for (const Object& d : defaults) {
    if (d.index >= 0x1000 && d.index < 0x2000) {
      if (Object* o = find(d.index, d.sub)) {
        o->value = d.value;
      }
    }
  }
}

EmulatedDrive::Object* EmulatedDrive::find(std::uint16_t index, std::uint8_t sub) {
  for (Object& o : objects_) {
    if (o.index == index && o.sub == sub) {
      return &o;
    }
  }
  return nullptr;
}

const EmulatedDrive::Object* EmulatedDrive::find(std::uint16_t index, std::uint8_t sub) const {
  for (const Object& o : objects_) {
    if (o.index == index && o.sub == sub) {
      return &o;
    }
  }
  return nullptr;
}

std::uint32_t EmulatedDrive::object_value(std::uint16_t index, std::uint8_t sub) const {
  const Object* o = find(index, sub);
  return o ? read_object(*o) : 0;
}

std::int32_t EmulatedDrive::position_actual() const {
  // Encoder counters wrap like the drive's 32-bit register.
  return static_cast<std::int32_t>(
      static_cast<std::uint32_t>(static_cast<std::int64_t>(std::llround(position_))));
}

std::uint32_t EmulatedDrive::read_object(const Object& o) const {
  switch (o.index) {
    case object::kStatusword: {
      std::uint16_t sw = encode_statusword(state_) | statusword::kRemote;
      if (state_ == DriveState::kOperationEnabled && std::abs(velocity_ - target_velocity_) < 1.0) {
        sw |= statusword::kTargetReached;
      }
      return sw;
    }
    case object::kModesOfOperationDisplay:
      return object_value(object::kModesOfOperation, 0);
    case object::kPositionActual:
      return static_cast<std::uint32_t>(position_actual());
    case object::kVelocityActual:
      return static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(velocity_)));
    case object::kErrorRegister:
      return error_code_ != 0 ? 0x01U : 0x00U;
    case object::kControlword:
      return controlword_;
    case object::kTargetVelocity:
      return static_cast<std::uint32_t>(target_velocity_);
    default:
      return o.value;
  }
}

std::uint32_t EmulatedDrive::mapping_bits(std::uint16_t mapping_index) const {
  const Object* count = find(mapping_index, 0);
  std::uint32_t bits = 0;
  for (std::uint8_t s = 1; count && s <= count->value; ++s) {
    if (const Object* e = find(mapping_index, s)) {
      bits += e->value & 0xFF;
    }
  }
  return bits;
}

std::uint32_t EmulatedDrive::check_write(const Object& o, std::uint32_t value) const {
  if (!o.writable) {
    return abort_code::kReadOnly;
  }
  const auto as_signed16 = static_cast<std::int16_t>(value & 0xFFFF);
  switch (o.index) {
    case object::kModesOfOperation: {
      const auto mode = static_cast<std::int8_t>(value & 0xFF);
      return mode == 0 || mode == kProfileVelocityMode ? 0 : abort_code::kValueRange;
    }
    case object::kQuickStopOption:
      return as_signed16 >= 0 && as_signed16 <= 8 ? 0 : abort_code::kValueRange;
    case object::kAbortConnectionOption:
      return as_signed16 >= 0 && as_signed16 <= 3 ? 0 : abort_code::kValueRange;
    default:
      break;
  }
  if (is_pdo_communication(o.index)) {
    if (o.sub == 1) {
      // The COB-ID is fixed to the predefined connection set; only bit 31 (valid) may change.
      return (value & 0x7FF) == (o.value & 0x7FF) && (value & 0x3FFFF800) == 0 ? 0 : abort_code::kValueRange;
    }
    const bool receive = is_receive_pdo(o.index);
    const bool ok = value <= 240 ? (receive || value >= 1) : (value == 254 || value == 255);
    return ok ? 0 : abort_code::kValueRange;
  }
  if (is_pdo_mapping(o.index)) {
    const Object* cob = find(communication_of(o.index), 1);
    if (cob && (cob->value & kPdoInvalid) == 0) {
      return abort_code::kDeviceState;  // CiA 301: remap only while the PDO is invalid
    }
    if (o.sub == 0) {
      if (value > 2) {
        return abort_code::kValueRange;
      }
      std::uint32_t bits = 0;
      for (std::uint8_t s = 1; s <= value; ++s) {
        const Object* e = find(o.index, s);
        if (!e || e->value == 0) {
          return abort_code::kCannotMap;
        }
        bits += e->value & 0xFF;
      }
      return bits <= 64 ? 0 : abort_code::kPdoTooLong;
    }
    const Object* count = find(o.index, 0);
    if (count && count->value != 0) {
      return abort_code::kDeviceState;  // sub 0 must be 0 while entries change
    }
    if (value == 0) {
      return 0;
    }
    const Object* target =
        find(static_cast<std::uint16_t>(value >> 16), static_cast<std::uint8_t>((value >> 8) & 0xFF));
    const bool receive = is_receive_pdo(o.index);
    if (!target || !target->mappable || (value & 0xFF) != 8U * target->size ||
        (receive && !target->writable)) {
      return abort_code::kCannotMap;
    }
  }
  return 0;
}

void EmulatedDrive::write_object(core::TimePoint now, Object& o, std::uint32_t value) {
  (void)now;
  o.value = value;
  switch (o.index) {
    case object::kControlword:
      apply_controlword(static_cast<std::uint16_t>(value));
      break;
    case object::kTargetVelocity:
      target_velocity_ = static_cast<std::int32_t>(value);
      break;
    case object::kConsumerHeartbeatTime:
      consumer_armed_ = false;
      consumer_expired_ = false;
      break;
    default:
      break;
  }
}

void EmulatedDrive::apply_controlword(std::uint16_t cw) {
  const Command command = decode_controlword(cw, controlword_);
  controlword_ = cw;
  const auto option = static_cast<std::int16_t>(object_value(object::kQuickStopOption, 0));
  const DriveState next = device_transition(state_, command, option);
  if (next == DriveState::kSwitchOnDisabled && state_ == DriveState::kFault) {
    error_code_ = 0;
  }
  if (next == DriveState::kQuickStopActive && option == 0) {
    state_ = DriveState::kSwitchOnDisabled;  // option 0: disable the drive function at once
    return;
  }
  state_ = next;
}

void EmulatedDrive::send(const CanFrame& f, Outbox& out) {
  if (!silent_) {
    (void)out.push_back(f);  // a full outbox loses the frame, like a congested bus
  }
}

void EmulatedDrive::send_emcy(std::uint16_t error_code, Outbox& out) {
  Emergency e;
  e.node = node_;
  e.error_code = error_code;
  e.error_register = 0x01;
  send(encode_emcy(e), out);
  ++emcy_sent_;
}

void EmulatedDrive::begin_fault(core::TimePoint now, std::uint16_t error_code, Outbox& out) {
  error_code_ = error_code;
  if (state_ != DriveState::kFault) {
    state_ = DriveState::kFaultReactionActive;
    fault_reaction_until_ = now + params_.fault_reaction_time;
  }
  send_emcy(error_code, out);
}

void EmulatedDrive::inject_fault(core::TimePoint now, std::uint16_t error_code, Outbox& out) {
  if (booted_) {
    begin_fault(now, error_code, out);
  }
}

void EmulatedDrive::force_state(core::TimePoint now, DriveState state) {
  state_ = state;
  if (state == DriveState::kFaultReactionActive) {
    fault_reaction_until_ = now + params_.fault_reaction_time;
  }
  if (state == DriveState::kFault || state == DriveState::kFaultReactionActive) {
    error_code_ = 0x1000;  // generic error
  }
}

void EmulatedDrive::power_cycle(core::TimePoint now) {
  reset_objects(false);
  booted_ = false;
  boot_at_ = now + params_.boot_delay;
  nmt_ = NmtState::kBootUp;
  state_ = DriveState::kNotReadyToSwitchOn;
  error_code_ = 0;
  ramp_ = 0.0;
  consumer_armed_ = false;
  consumer_expired_ = false;
  rpdo_pending_ = false;
  sync_count_ = 0;
}

void EmulatedDrive::leave_operational_nmt(core::TimePoint now, Outbox& out) {
  // Losing the PDO connection while powered is a communication error: react as 0x6007 says.
  if (state_ == DriveState::kOperationEnabled) {
    const auto option = static_cast<std::int16_t>(object_value(object::kAbortConnectionOption, 0));
    if (option == 1) {
      begin_fault(now, kEmcyHeartbeat, out);
    } else if (option == 2) {
      state_ = DriveState::kSwitchOnDisabled;
    } else if (option == 3) {
      apply_controlword(controlword::kQuickStop);
    }
  }
}

void EmulatedDrive::consumer_timeout(core::TimePoint now, Outbox& out) {
  consumer_expired_ = true;
  const auto option = static_cast<std::int16_t>(object_value(object::kAbortConnectionOption, 0));
  if (option == 1) {
    begin_fault(now, kEmcyHeartbeat, out);  // sends the EMCY itself
    return;
  }
  send_emcy(kEmcyHeartbeat, out);
  if (option == 2 && state_ != DriveState::kFault) {
    state_ = DriveState::kSwitchOnDisabled;
  } else if (option == 3 && state_ == DriveState::kOperationEnabled) {
    apply_controlword(controlword::kQuickStop);
  }
}

void EmulatedDrive::handle_nmt(core::TimePoint now, NmtCommand command) {
  switch (command) {
    case NmtCommand::kStart:
      if (nmt_ == NmtState::kPreOperational || nmt_ == NmtState::kStopped) {
        nmt_ = NmtState::kOperational;
      }
      break;
    case NmtCommand::kStop:
    case NmtCommand::kEnterPreOperational: {
      const bool was_operational = nmt_ == NmtState::kOperational;
      nmt_ = command == NmtCommand::kStop ? NmtState::kStopped : NmtState::kPreOperational;
      if (was_operational && state_ == DriveState::kOperationEnabled) {
        // Quick stop without EMCY (an NMT command is not an error).
        const auto option = static_cast<std::int16_t>(object_value(object::kAbortConnectionOption, 0));
        if (option == 2) {
          state_ = DriveState::kSwitchOnDisabled;
        } else if (option != 0) {
          apply_controlword(controlword::kQuickStop);
        }
      }
      break;
    }
    case NmtCommand::kResetNode:
      power_cycle(now);
      break;
    case NmtCommand::kResetCommunication:
      reset_objects(true);
      booted_ = false;
      boot_at_ = now + params_.boot_delay;
      nmt_ = NmtState::kBootUp;
      consumer_armed_ = false;
      consumer_expired_ = false;
      if (state_ == DriveState::kOperationEnabled) {
        apply_controlword(controlword::kQuickStop);
      }
      break;
  }
}

void EmulatedDrive::handle_sdo(core::TimePoint now, const SdoRequest& req, Outbox& out) {
  Object* o = find(req.index, req.sub);
  if (!o) {
    bool index_exists = false;
    for (const Object& x : objects_) {
      index_exists = index_exists || x.index == req.index;
    }
    send(encode_sdo_abort(false, node_, req.index, req.sub,
                          index_exists ? abort_code::kNoSubIndex : abort_code::kNoObject),
         out);
    return;
  }
  if (req.kind == SdoRequest::Kind::kUpload) {
    send(encode_sdo_upload_reply(node_, req.index, req.sub, read_object(*o), o->size), out);
    return;
  }
  if (req.size != 0 && req.size != o->size) {
    send(encode_sdo_abort(false, node_, req.index, req.sub, abort_code::kLengthMismatch), out);
    return;
  }
  const std::uint32_t value = o->size >= 4 ? req.value : req.value & ((1U << (8 * o->size)) - 1);
  if (const std::uint32_t code = check_write(*o, value); code != 0) {
    send(encode_sdo_abort(false, node_, req.index, req.sub, code), out);
    return;
  }
  write_object(now, *o, value);
  send(encode_sdo_download_ack(node_, req.index, req.sub), out);
}

void EmulatedDrive::handle_rpdo(core::TimePoint now, const CanFrame& frame, Outbox& out) {
  const std::uint32_t bits = mapping_bits(object::kRpdo1Mapping);
  if (frame.dlc * 8U < bits) {
    send_emcy(kEmcyPdoLength, out);
    return;
  }
  std::uint32_t at = 0;
  const Object* count = find(object::kRpdo1Mapping, 0);
  for (std::uint8_t s = 1; count && s <= count->value; ++s) {
    const Object* e = find(object::kRpdo1Mapping, s);
    if (!e) {
      continue;
    }
    const std::uint32_t entry_bits = e->value & 0xFF;
    std::uint32_t value = 0;
    for (std::uint32_t b = 0; b < entry_bits / 8; ++b) {
      value |= std::uint32_t{frame.data[at / 8 + b]} << (8 * b);
    }
    at += entry_bits;
    if (Object* target = find(static_cast<std::uint16_t>(e->value >> 16),
                              static_cast<std::uint8_t>((e->value >> 8) & 0xFF))) {
      write_object(now, *target, value);
    }
  }
}

void EmulatedDrive::send_tpdos(Outbox& out) {
  for (std::uint16_t comm : {object::kTpdo1Communication, object::kTpdo2Communication}) {
    const Object* cob = find(comm, 1);
    const Object* type = find(comm, 2);
    if (!cob || (cob->value & kPdoInvalid) != 0 || !type) {
      continue;
    }
    if (type->value >= 1 && type->value <= 240 && sync_count_ % type->value != 0) {
      continue;
    }
    const auto mapping = static_cast<std::uint16_t>(comm + 0x200);
    const Object* count = find(mapping, 0);
    if (!count || count->value == 0) {
      continue;
    }
    CanFrame f;
    f.id = cob->value & 0x7FF;
    std::uint32_t at = 0;
    for (std::uint8_t s = 1; s <= count->value; ++s) {
      const Object* e = find(mapping, s);
      const Object* source = e ? find(static_cast<std::uint16_t>(e->value >> 16),
                                      static_cast<std::uint8_t>((e->value >> 8) & 0xFF))
                               : nullptr;
      if (!source) {
        continue;
      }
      const std::uint32_t value = read_object(*source);
      for (std::uint32_t b = 0; b < (e->value & 0xFF) / 8 && at / 8 + b < 8; ++b) {
        f.data[at / 8 + b] = static_cast<std::uint8_t>((value >> (8 * b)) & 0xFF);
      }
      at += e->value & 0xFF;
    }
    f.dlc = static_cast<std::uint8_t>(at / 8);
    send(f, out);
  }
}

void EmulatedDrive::handle(core::TimePoint now, const CanFrame& frame, Outbox& out) {
  if (!booted_) {
    return;  // initialising: deaf
  }
  if (auto nmt = decode_nmt(frame)) {
    if (nmt->node == 0 || nmt->node == node_) {
      handle_nmt(now, nmt->command);
    }
    return;
  }
  const bool operational = nmt_ == NmtState::kOperational;
  if (is_sync(frame)) {
    if (operational) {
      ++sync_count_;
      const Object* rtype = find(object::kRpdo1Communication, 2);
      if (rpdo_pending_ && rtype && rtype->value <= 240) {
        CanFrame pending;
        pending.dlc = 6;
        put_u16(pending.data, 0, pending_rpdo_cw_);
        put_u32(pending.data, 2, static_cast<std::uint32_t>(pending_rpdo_target_));
        rpdo_pending_ = false;
        handle_rpdo(now, pending, out);
      }
      send_tpdos(out);
    }
    return;
  }
  if (frame.id == kSdoRequestBase + node_) {
    if (nmt_ == NmtState::kStopped) {
      return;
    }
    if (auto req = decode_sdo_request(frame)) {
      handle_sdo(now, *req, out);
    } else if (frame.dlc == 8) {
      send(encode_sdo_abort(false, node_, get_u16(frame.data, 1), frame.data[3],
                            abort_code::kCommandSpecifier),
           out);
    }
    return;
  }
  const Object* rcob = find(object::kRpdo1Communication, 1);
  if (rcob && frame.id == (rcob->value & 0x7FF) && (rcob->value & kPdoInvalid) == 0) {
    if (!operational) {
      return;
    }
    const Object* rtype = find(object::kRpdo1Communication, 2);
    if (rtype && rtype->value <= 240) {
      // Synchronous RPDO: latch it, act on the next SYNC. Our mapping is always 6 bytes when latched.
      pending_rpdo_cw_ = get_u16(frame.data, 0);
      pending_rpdo_target_ = static_cast<std::int32_t>(get_u32(frame.data, 2));
      rpdo_pending_ = true;
      return;
    }
    handle_rpdo(now, frame, out);
    return;
  }
  const std::uint32_t consumer = object_value(object::kConsumerHeartbeatTime, 1);
  const std::uint32_t watched = (consumer >> 16) & 0x7F;
  if ((consumer & 0xFFFF) != 0 && frame.id == kHeartbeatBase + watched && frame.dlc == 1) {
    last_master_heartbeat_ = now;
    consumer_armed_ = true;
    consumer_expired_ = false;
  }
}

void EmulatedDrive::integrate(double dt) {
  if (dt <= 0.0) {
    return;
  }
  const bool velocity_mode =
      static_cast<std::int8_t>(object_value(object::kModesOfOperation, 0)) == kProfileVelocityMode;
  const bool halted = (controlword_ & controlword::kHalt) != 0;
  double goal = 0.0;
  double rate = 0.0;  // units per second, 0 = no ramp (torque off: the motor coasts through the lag)
  if (state_ == DriveState::kOperationEnabled) {
    goal = velocity_mode && !halted ? static_cast<double>(target_velocity_) : 0.0;
    const bool speeding_up = std::abs(goal) > std::abs(ramp_) && goal * ramp_ >= 0.0;
    rate = static_cast<double>(
        object_value(speeding_up ? object::kProfileAcceleration : object::kProfileDeceleration, 0));
  } else if (state_ == DriveState::kQuickStopActive || state_ == DriveState::kFaultReactionActive) {
    rate = static_cast<double>(object_value(object::kQuickStopDeceleration, 0));
  }
  if (rate <= 0.0) {
    ramp_ = goal;
  } else {
    const double step = rate * dt;
    ramp_ = std::abs(goal - ramp_) <= step ? goal : ramp_ + (goal > ramp_ ? step : -step);
  }
  const double tau = params_.lag_time_constant_s;
  velocity_ += (ramp_ - velocity_) * (tau > 0.0 ? 1.0 - std::exp(-dt / tau) : 1.0);
  if (std::abs(velocity_) < 1e-3 && ramp_ == 0.0) {
    velocity_ = 0.0;
  }
  position_ += velocity_ / 60.0 * params_.counts_per_rev * dt;
}

void EmulatedDrive::step(core::TimePoint now, Outbox& out) {
  const double dt = stepped_ ? core::to_seconds(now - last_step_) : 0.0;
  last_step_ = now;
  if (!stepped_) {
    stepped_ = true;
    boot_at_ = now + params_.boot_delay;
  }
  if (!booted_) {
    if (now < boot_at_) {
      integrate(dt);
      return;
    }
    booted_ = true;
    nmt_ = NmtState::kPreOperational;
    if (state_ == DriveState::kNotReadyToSwitchOn) {
      state_ = DriveState::kSwitchOnDisabled;  // self-test passed
    }
    send(encode_heartbeat(node_, NmtState::kBootUp), out);
    last_heartbeat_sent_ = now;
  }
  const auto producer_ms = object_value(object::kProducerHeartbeatTime, 0);
  if (producer_ms != 0 && !heartbeat_silent_ &&
      now - last_heartbeat_sent_ >= std::chrono::milliseconds(producer_ms)) {
    send(encode_heartbeat(node_, nmt_), out);
    last_heartbeat_sent_ = now;
  }
  const std::uint32_t consumer = object_value(object::kConsumerHeartbeatTime, 1);
  const std::uint32_t consumer_ms = consumer & 0xFFFF;
  if (consumer_ms != 0 && consumer_armed_ && !consumer_expired_ &&
      now - last_master_heartbeat_ > std::chrono::milliseconds(consumer_ms)) {
    consumer_timeout(now, out);
  }
  integrate(dt);
  if (state_ == DriveState::kNotReadyToSwitchOn) {
    state_ = DriveState::kSwitchOnDisabled;  // self-test passed
  }
  if (state_ == DriveState::kFaultReactionActive && now >= fault_reaction_until_ && ramp_ == 0.0) {
    state_ = DriveState::kFault;
  }
  if (state_ == DriveState::kQuickStopActive && ramp_ == 0.0) {
    const auto option = static_cast<std::int16_t>(object_value(object::kQuickStopOption, 0));
    if (option >= 1 && option <= 3) {
      state_ = DriveState::kSwitchOnDisabled;  // the quick stop is complete
    }
  }
}

}  // namespace robogame::rig

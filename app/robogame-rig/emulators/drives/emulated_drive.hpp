#pragma once
// One emulated CiA 402 drive in profile velocity mode, as the master sees it on the bus: NMT slave with
// boot-up and heartbeat, an SDO server over a small object dictionary (expedited only, with CiA 301 abort
// codes), PDO mapping by the CiA 301 procedure, the CiA 402 power state machine, the heartbeat consumer
// (0x1016) with the abort connection reaction (0x6007), and a motor: target velocity -> profile ramp ->
// first-order lag -> velocity actual, integrated into encoder counts.
//
// Units: velocities in the drive's units (rpm of the motor shaft here), accelerations in units per second.
// Fault knobs: inject_fault, send_emcy, set_silent, power_cycle.

#include <array>
#include <cstdint>

#include "firmware/core/fixed_vector.hpp"
#include "firmware/core/time.hpp"
#include "firmware/protocol/cia402/can_frame.hpp"
#include "firmware/protocol/cia402/cia301.hpp"
#include "firmware/protocol/cia402/cia402.hpp"

namespace robogame::rig {

struct EmulatedDriveParams {
  core::Duration boot_delay = core::from_seconds(0.05);  // power-on or reset to the boot-up message
  double lag_time_constant_s = 0.04;                     // motor behind the profile ramp
  double counts_per_rev = 2000.0;                        // encoder counts per motor revolution
  core::Duration fault_reaction_time = core::from_seconds(0.02);
  // The factory mapping: false = RPDO1 {0x6040}, TPDO1 {0x6041}, TPDO2 {0x6064} (the master must remap);
  // true = already the mapping the master wants (for its check mode).
  bool preset_mapping = false;
};

using Outbox = core::IFixedVector<protocol::CanFrame>;

class EmulatedDrive {
 public:
  EmulatedDrive(std::uint8_t node, const EmulatedDriveParams& params);

  // Handles one frame from the bus (anything; frames for other nodes are ignored). Replies go to `out`
  // (full outbox: the reply is lost, as on a congested bus).
  void handle(core::TimePoint now, const protocol::CanFrame& frame, Outbox& out);
  // Advances time: boot-up, heartbeat, consumer timeout, fault reaction, the motor. Call at least every
  // few milliseconds of emulated time.
  void step(core::TimePoint now, Outbox& out);

  // Fault knobs.
  void inject_fault(core::TimePoint now, std::uint16_t error_code, Outbox& out);  // fault reaction + EMCY
  void send_emcy(std::uint16_t error_code, Outbox& out);                          // EMCY only
  void set_silent(bool silent) { silent_ = silent; }                              // sends nothing at all
  void power_cycle(core::TimePoint now);                                          // reboot, defaults back
  void set_heartbeat_silent(bool silent) { heartbeat_silent_ = silent; }          // only the heartbeat stops
  // Puts the power state machine into `state` at once (tests of the master's enable sequence).
  void force_state(core::TimePoint now, protocol::cia402::DriveState state);

  std::uint8_t node() const { return node_; }
  protocol::cia402::DriveState state() const { return state_; }
  protocol::cia301::NmtState nmt_state() const { return nmt_; }
  bool booted() const { return booted_; }
  double velocity_actual() const { return velocity_; }
  std::int32_t position_actual() const;
  std::int32_t target_velocity() const { return target_velocity_; }
  bool master_heartbeat_lost() const { return consumer_expired_; }
  std::uint32_t emcy_sent() const { return emcy_sent_; }
  // Value of an object, for tests; 0 when it does not exist.
  std::uint32_t object_value(std::uint16_t index, std::uint8_t sub) const;

 private:
  struct Object {
    std::uint16_t index;
    std::uint8_t sub;
    std::uint8_t size;  // bytes
    bool writable;
    bool mappable;
    std::uint32_t value;
  };
  static constexpr std::size_t kObjects = 40;

  void reset_objects(bool communication_only);
  Object* find(std::uint16_t index, std::uint8_t sub);
  const Object* find(std::uint16_t index, std::uint8_t sub) const;
  std::uint32_t read_object(const Object& o) const;
  std::uint32_t check_write(const Object& o, std::uint32_t value) const;  // abort code or 0
  void write_object(core::TimePoint now, Object& o, std::uint32_t value);
  void handle_sdo(core::TimePoint now, const protocol::cia301::SdoRequest& req, Outbox& out);
  void handle_nmt(core::TimePoint now, protocol::cia301::NmtCommand command);
  void handle_rpdo(core::TimePoint now, const protocol::CanFrame& frame, Outbox& out);
  void apply_controlword(std::uint16_t cw);
  void send_tpdos(Outbox& out);
  void send(const protocol::CanFrame& f, Outbox& out);
  void begin_fault(core::TimePoint now, std::uint16_t error_code, Outbox& out);
  void consumer_timeout(core::TimePoint now, Outbox& out);
  void leave_operational_nmt(core::TimePoint now, Outbox& out);
  std::uint32_t mapping_bits(std::uint16_t mapping_index) const;
  void integrate(double dt);

  std::uint8_t node_;
  EmulatedDriveParams params_;
  core::FixedVector<Object, kObjects> objects_;

  bool booted_ = false;
  core::TimePoint boot_at_{};
  protocol::cia301::NmtState nmt_ = protocol::cia301::NmtState::kBootUp;
  protocol::cia402::DriveState state_ = protocol::cia402::DriveState::kNotReadyToSwitchOn;
  std::uint16_t controlword_ = 0;
  std::int32_t target_velocity_ = 0;
  std::uint16_t pending_rpdo_cw_ = 0;  // RPDO with a synchronous transmission type waits for SYNC
  std::int32_t pending_rpdo_target_ = 0;
  bool rpdo_pending_ = false;
  std::uint16_t error_code_ = 0;
  bool silent_ = false;
  bool heartbeat_silent_ = false;

  double ramp_ = 0.0;      // profile generator output
  double velocity_ = 0.0;  // velocity actual
  double position_ = 0.0;  // counts
  core::TimePoint last_step_{};
  bool stepped_ = false;
  core::TimePoint last_heartbeat_sent_{};
  core::TimePoint fault_reaction_until_{};

  bool consumer_armed_ = false;  // a master heartbeat was seen since 0x1016 was set
  bool consumer_expired_ = false;
  core::TimePoint last_master_heartbeat_{};
  std::uint32_t sync_count_ = 0;
  std::uint32_t emcy_sent_ = 0;
};

}  // namespace robogame::rig

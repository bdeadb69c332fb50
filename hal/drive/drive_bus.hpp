#pragma once
// The three wheel drives on one CAN bus, as a CANopen master sees them (docs/can.md has every frame and the
// sequences). A state machine stepped once per control tick with `now` passed in; it never blocks:
//
//   read(now)               take in every pending frame, track each drive, detect faults
//   write(now, setpoints)   send NMT / SDO as bring-up needs, RPDO1 to every drive, SYNC, the master
//   heartbeat
//
// Bring-up per drive: NMT reset node -> wait for boot-up -> SDO configuration (or mapping check) -> NMT start
// -> CiA 402 enable sequence. Setpoints reach the motors only while all three drives are operation enabled
// (running). Whether their TPDO1s are too old is the core's verdict ([safety] drives_timeout_s, on
// status().stamp), not the bus's: a drive whose TPDO1s stop gets zero setpoints from the core, and a quick
// stop here once its heartbeat is stale too. On any fault (a drive's heartbeat stale, EMCY, fault state,
// leaving operation enabled, bus-off, transport failure) every drive gets a quick stop on that same tick;
// after the cause has been gone for recovery_hold the drives are brought up again (fault reset, re-enable;
// full reconfiguration for a drive that rebooted) without restarting the service.
//
// Setpoints are motor-shaft rpm in the OpenRobotino wheel order (firmware/motion's WheelSpeeds).

#include <array>
#include <cstdint>
#include <vector>

#include "firmware/core/device_status.hpp"
#include "firmware/core/fixed_vector.hpp"
#include "firmware/core/time.hpp"
#include "firmware/motion/wheel_odometry.hpp"
#include "firmware/protocol/cia402/cia301.hpp"
#include "firmware/protocol/cia402/cia402.hpp"
#include "hal/can/can_transport.hpp"

namespace robogame::hal::drive {

inline constexpr std::size_t kDrives = 3;

enum class MappingMode : std::uint8_t {
  kConfigure,  // write RPDO1 / TPDO1 / TPDO2 mapping by the CiA 301 procedure
  kCheck,      // read the drive's mapping and refuse the drive if it differs
};

struct DriveParams {
  std::array<std::uint8_t, kDrives> node_ids{1, 2, 3};
  std::uint8_t master_node_id = 0x7F;  // our heartbeat is 0x700 + this

  core::Duration boot_timeout = core::from_seconds(2.0);    // NMT reset -> boot-up
  core::Duration sdo_timeout = core::from_seconds(0.1);     // per SDO request
  unsigned sdo_attempts = 3;                                // per request before the drive is failed
  core::Duration enable_timeout = core::from_seconds(1.0);  // NMT start -> operation enabled
  core::Duration retry_delay = core::from_seconds(1.0);     // failed bring-up -> next attempt
  core::Duration recovery_hold = core::from_seconds(0.5);   // cause gone this long -> recover

  std::uint16_t drive_heartbeat_ms = 50;                        // 0x1017, the drives' heartbeat period
  core::Duration heartbeat_timeout = core::from_seconds(0.15);  // a drive's heartbeat older than this: fault
  std::uint16_t master_heartbeat_ms = 50;                       // our heartbeat period
  std::uint16_t drive_consumer_ms = 150;  // 0x1016: a drive stops this long after our last heartbeat

  // Profile (drive units: rpm and rpm/s of the motor shaft unless units_per_rpm says otherwise).
  std::uint32_t profile_acceleration = 8000;      // 0x6083
  std::uint32_t profile_deceleration = 8000;      // 0x6084
  std::uint32_t quick_stop_deceleration = 20000;  // 0x6085
  std::int16_t quick_stop_option = 2;             // 0x605A: quick stop ramp, then switch on disabled
  std::int16_t abort_connection_option = 3;       // 0x6007: quick stop on lost communication

  MappingMode mapping = MappingMode::kConfigure;
  bool map_position = true;       // TPDO2 = position actual 0x6064
  double units_per_rpm = 1.0;     // target / actual velocity units per motor rpm
  double max_motor_rpm = 4000.0;  // setpoints beyond this are clamped (the core limits first)
};

enum class DrivePhase : std::uint8_t {
  kWaitBoot,   // NMT reset sent, waiting for the boot-up message
  kConfigure,  // SDO configuration running
  kStarting,   // NMT start sent, waiting for an operational heartbeat
  kEnabling,   // CiA 402 enable sequence
  kEnabled,    // operation enabled
  kFailed,     // bring-up failed (error() says why); retried after retry_delay
};

// Why the drives were stopped (bit set).
enum FaultCause : std::uint32_t {
  kFaultNone = 0,
  kFaultHeartbeatStale = 1U << 0,
  // 1U << 1 was "TPDO stale": the core judges the TPDO1s' age (status().stamp).
  kFaultEmcy = 1U << 2,
  kFaultDriveFault = 1U << 3,     // statusword: fault or fault reaction active
  kFaultLeftOperation = 1U << 4,  // left operation enabled or NMT operational, or rebooted
  kFaultBusOff = 1U << 5,
  kFaultTransport = 1U << 6,  // read/write failure or the rig hung up
};

struct DriveReport {
  std::uint8_t node = 0;
  DrivePhase phase = DrivePhase::kWaitBoot;
  protocol::cia402::DriveState state = protocol::cia402::DriveState::kUnknown;
  protocol::cia301::NmtState nmt = protocol::cia301::NmtState::kBootUp;
  bool heartbeat_seen = false;
  core::TimePoint last_heartbeat{};
  bool tpdo_seen = false;
  core::TimePoint last_tpdo{};
  std::uint16_t statusword = 0;
  double velocity_rpm = 0.0;         // velocity actual
  std::int32_t position_counts = 0;  // position actual (TPDO2)
  bool position_seen = false;
  std::uint16_t last_emcy_code = 0;
  std::uint32_t causes = kFaultNone;  // causes of the latest stop this drive was part of
};

struct DriveCounters {
  std::uint64_t faults = 0;      // stops
  std::uint64_t recoveries = 0;  // running again after a stop
  std::uint64_t emcy = 0;
  std::uint64_t sdo_timeouts = 0;
  std::uint64_t sdo_aborts = 0;
  std::uint64_t boot_timeouts = 0;
  std::uint64_t bringup_failures = 0;
  std::uint64_t tx_failures = 0;
  std::uint64_t bad_setpoints = 0;  // non-finite setpoints (sent as 0)
  std::uint64_t clamped_setpoints = 0;
};

// What the odometry (firmware/motion) needs from the drives: stamp = the oldest of the three latest TPDO1s,
// valid while all three run, positions from TPDO2 of all three.
using WheelFeedback = motion::WheelSample;
static_assert(motion::kWheels == kDrives);

enum class BusPhase : std::uint8_t {
  kBringUp,   // some drive not yet operation enabled; targets are 0
  kRunning,   // all operation enabled: setpoints go out
  kStopping,  // a fault: quick stop to every drive until the cause has been gone for recovery_hold
};

class DriveBus {
 public:
  // Start-up only (allocates the configuration list). The transport must outlive the bus. Never fails:
  // bring-up problems show in phase(), error() and the counters.
  DriveBus(const DriveParams& params, can::CanTransport& transport);

  // The receive filters to open the transport with: EMCY, TPDO1, TPDO2, SDO reply and heartbeat of our
  // nodes. Returns them; never fails.
  static std::vector<can::CanFilter> receive_filters(const DriveParams& params);

  // Takes in every pending frame and advances the state machines to `now`. Never fails; transport errors
  // become the kFaultTransport cause.
  void read(core::TimePoint now);
  // Sends this tick's frames. `motor_rpm` are used only while running; a non-finite value makes every target
  // 0 on this tick. Never fails; send failures are counted.
  void write(core::TimePoint now, const std::array<double, kDrives>& motor_rpm);

  // One cycle of the orderly stop, after the wheels stand (zero setpoints through write() until then):
  // the first call sends "disable operation" (operation enabled -> switched on), the second "shutdown"
  // (-> ready to switch on, the power stage off), each as RPDO1 with target 0 to every drive and a SYNC,
  // on which they take effect. Call it once per period instead of write(). Returns true once both were
  // sent; never fails (send failures are counted). Drives stopped by a fault are left in their quick stop:
  // call it only while running().
  bool disable_step(core::TimePoint now);
  // The whole orderly stop (SIGTERM), one call per period instead of read() and write(): takes in the
  // frames, sends zero setpoints until every wheel turns slower than kStandingRpm or `ramp_limit` has
  // passed since the first call, then runs disable_step() to its end. Returns true when the stop is
  // complete: at once when the drives were not running at the first call, and as soon as a fault
  // quick-stops them meanwhile (they are left in their quick stop). Never fails; disabled() says whether
  // the disable sequence went out.
  bool stop_step(core::TimePoint now, core::Duration ramp_limit);
  // True once disable_step() has sent both of its cycles. Never fails.
  bool disabled() const { return disable_cycles_ >= 2; }
  static constexpr double kStandingRpm = 1.0;

  // The bus's phase, and whether setpoints go out (all three operation enabled). Never fail.
  BusPhase phase() const { return bus_phase_; }
  bool running() const { return bus_phase_ == BusPhase::kRunning; }
  // What the bus saw, for the core to judge: ok while running; stamp = the oldest of the latest TPDO1s.
  // Never fails.
  core::DeviceStatus status() const;
  // The motor speeds and positions for the odometry (valid only while running). Never fails.
  WheelFeedback feedback() const;
  // Drive i (0..kDrives-1; i out of range is undefined) and the bus's counters. Never fail.
  const DriveReport& report(std::size_t i) const { return drives_[i].report; }
  const DriveCounters& counters() const { return counters_; }
  // Causes of the current (or latest) stop, bus-wide. Never fails.
  std::uint32_t stop_causes() const { return stop_causes_; }
  // The latest error as one line naming the node, e.g. "drive node 2: no boot-up ...". Empty when none;
  // never fails.
  const char* error() const { return error_; }
  // Per drive (i < kDrives), the latest error; empty when none; never fails.
  const char* drive_error(std::size_t i) const { return drives_[i].error; }

 private:
  struct SdoStep {
    bool check = false;  // upload and compare instead of download
    std::uint16_t index = 0;
    std::uint8_t sub = 0;
    std::uint8_t size = 0;
    std::uint32_t value = 0;
  };
  static constexpr std::size_t kMaxSteps = 40;

  struct Drive {
    DriveReport report;
    core::TimePoint phase_since{};
    bool boot_seen = false;     // a boot-up message since the last reset we sent
    bool rebooted = false;      // a boot-up while configured: needs the full bring-up
    bool reset_pending = true;  // send NMT reset node on the next write
    bool start_pending = false;
    core::FixedVector<SdoStep, kMaxSteps> steps;
    std::size_t step = 0;
    bool sdo_outstanding = false;
    core::TimePoint sdo_sent{};
    unsigned sdo_attempts = 0;
    std::uint16_t controlword = 0;  // sent on the previous cycle
    std::uint32_t tick_causes = 0;  // seen during this read
    char error[200] = "";
  };

  void build_steps(Drive& d) const;
  void handle_frame(core::TimePoint now, const protocol::CanFrame& frame);
  void handle_sdo_reply(core::TimePoint now, Drive& d, const protocol::cia301::SdoReply& reply);
  void advance_drive(core::TimePoint now, Drive& d);
  void enter(core::TimePoint now, Drive& d, DrivePhase phase);
  void fail(core::TimePoint now, Drive& d);
  std::uint32_t running_causes(core::TimePoint now, Drive& d) const;
  std::uint32_t persisting_causes(core::TimePoint now, const Drive& d) const;
  void begin_stop(core::TimePoint now, std::uint32_t causes);
  void begin_recovery(core::TimePoint now);
  void send(core::TimePoint now, const protocol::CanFrame& frame);
  std::int32_t target_units(double rpm);
  void set_error(Drive* d, const char* fmt, ...) __attribute__((format(printf, 3, 4)));

  DriveParams params_;
  can::CanTransport& transport_;
  std::array<Drive, kDrives> drives_;
  BusPhase bus_phase_ = BusPhase::kBringUp;
  bool recovering_ = false;
  std::uint32_t stop_causes_ = kFaultNone;
  std::uint32_t bus_tick_causes_ = kFaultNone;
  core::TimePoint last_cause_at_{};
  core::TimePoint last_master_heartbeat_{};
  bool master_heartbeat_sent_ = false;
  bool started_ = false;
  unsigned disable_cycles_ = 0;  // disable_step() calls so far: 0, 1 (disable operation sent), 2 (done)
  enum class StopPhase : std::uint8_t { kIdle, kRamp, kDisable, kDone };
  StopPhase stop_phase_ = StopPhase::kIdle;  // stop_step()'s progress
  core::TimePoint stop_started_{};
  DriveCounters counters_;
  char error_[200] = "";
};

// Returns a stable lower-case name of a phase ("configure"). Never fails.
const char* drive_phase_name(DrivePhase phase);
// Writes the names of the causes in `causes` ("heartbeat stale, EMCY") into out. Returns out.
const char* fault_cause_names(std::uint32_t causes, char* out, std::size_t size);

}  // namespace robogame::hal::drive

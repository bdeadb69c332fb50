// The emulated drives on their own: what the rig promises a master (boot-up, SDO answers, the stop on their
// own heartbeat consumer timeout when the controller dies).
#include <gtest/gtest.h>

#include "test/unit/drive/harness.hpp"

namespace robogame::rig {
namespace {

using protocol::CanFrame;
using protocol::cia402::DriveState;
namespace object = protocol::cia402::object;

TEST(EmulatedDrives, StopAfterTheirHeartbeatTimeoutWhenTheControllerDies) {
  test::DriveRig rig;
  ASSERT_TRUE(rig.ok()) << rig.error;
  ASSERT_TRUE(rig.bring_up());
  rig.setpoints = {1500.0, -1500.0, 1500.0};
  for (int i = 0; i < 50; ++i) {
    rig.tick();
  }
  ASSERT_NEAR(rig.emulator->drive(0).velocity_actual(), 1500.0, 2.0);
  // The controller dies: from now on only the emulator runs, in 5 ms steps.
  const core::TimePoint died = rig.now - test::kTick;  // the last tick that sent anything
  core::TimePoint t = rig.now;
  const core::Duration timeout = std::chrono::milliseconds(rig.params_.drive_consumer_ms);
  // The last master heartbeat may be up to one heartbeat period older than the last tick.
  const core::Duration earliest = timeout - std::chrono::milliseconds(rig.params_.master_heartbeat_ms);
  while (t < died + earliest) {
    rig.emulator->step(t);
    for (std::size_t i = 0; i < 3; ++i) {
      ASSERT_EQ(rig.emulator->drive(i).state(), DriveState::kOperationEnabled) << "stopped too early";
    }
    t += std::chrono::milliseconds(5);
  }
  EXPECT_NEAR(std::abs(rig.emulator->drive(1).velocity_actual()), 1500.0, 2.0);
  while (t < died + timeout + std::chrono::milliseconds(10)) {
    rig.emulator->step(t);
    t += std::chrono::milliseconds(5);
  }
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(rig.emulator->drive(i).master_heartbeat_lost());
    EXPECT_NE(rig.emulator->drive(i).state(), DriveState::kOperationEnabled);
  }
  // Quick stop ramp 20000 rpm/s from 1500 rpm: 75 ms, then the lag. Half a second later all are still.
  const core::TimePoint until = t + std::chrono::milliseconds(500);
  while (t < until) {
    rig.emulator->step(t);
    t += std::chrono::milliseconds(5);
  }
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(rig.emulator->drive(i).object_value(object::kVelocityActual, 0), 0U);  // as 0x606C reports it
    EXPECT_EQ(rig.emulator->drive(i).state(), DriveState::kSwitchOnDisabled);        // 0x605A = 2
    EXPECT_GE(rig.emulator->drive(i).emcy_sent(), 1U);                               // 0x8130 heartbeat error
  }
}

TEST(EmulatedDrive, AnswersSdoWithTheTableAbortCodes) {
  EmulatedDrive d(4, EmulatedDriveParams{});
  core::FixedVector<CanFrame, 16> out;
  core::TimePoint t = core::time_from_ns(0);
  d.step(t, out);
  t += std::chrono::milliseconds(100);
  d.step(t, out);
  ASSERT_EQ(out.size(), 1U);  // boot-up
  EXPECT_EQ(out[0].id, 0x704U);
  EXPECT_EQ(out[0].data[0], 0x00);
  out.clear();

  auto request = [&](const CanFrame& f) {
    out.clear();
    d.handle(t, f, out);
    EXPECT_EQ(out.size(), 1U);
    return out.empty() ? CanFrame{} : out[0];
  };
  using namespace protocol::cia301;
  // Upload of the device type: 0x00020192 (CiA 402 drive).
  CanFrame r = request(encode_sdo_upload_request(4, 0x1000, 0));
  EXPECT_EQ(r.id, 0x584U);
  EXPECT_EQ(r.data[0], 0x43);
  EXPECT_EQ(get_u32(r.data, 4), 0x00020192U);
  // Writing the statusword: read-only.
  r = request(encode_sdo_download(4, 0x6041, 0, 0x0F, 2));
  EXPECT_EQ(r.data[0], 0x80);
  EXPECT_EQ(get_u32(r.data, 4), 0x06010002U);
  // No such object / sub-index.
  r = request(encode_sdo_upload_request(4, 0x2345, 0));
  EXPECT_EQ(get_u32(r.data, 4), 0x06020000U);
  r = request(encode_sdo_upload_request(4, 0x6060, 7));
  EXPECT_EQ(get_u32(r.data, 4), 0x06090011U);
  // Wrong length for 0x6060 (one byte).
  r = request(encode_sdo_download(4, 0x6060, 0, 3, 2));
  EXPECT_EQ(get_u32(r.data, 4), 0x06070010U);
  // Mapping while the PDO is valid: device state.
  r = request(encode_sdo_download(4, 0x1A00, 0, 0, 1));
  EXPECT_EQ(get_u32(r.data, 4), 0x08000022U);
  // Mapping an object that cannot be mapped (the profile acceleration) after invalidating the PDO.
  r = request(encode_sdo_download(4, 0x1800, 1, 0x80000184U, 4));
  EXPECT_EQ(r.data[0], 0x60);
  r = request(encode_sdo_download(4, 0x1A00, 0, 0, 1));
  EXPECT_EQ(r.data[0], 0x60);
  r = request(encode_sdo_download(4, 0x1A00, 1, 0x60830020U, 4));
  EXPECT_EQ(get_u32(r.data, 4), 0x06040041U);
  // A good write: acknowledged and applied.
  r = request(encode_sdo_download(4, 0x6060, 0, 3, 1));
  EXPECT_EQ(r.data[0], 0x60);
  EXPECT_EQ(d.object_value(object::kModesOfOperation, 0), 3U);
}

}  // namespace
}  // namespace robogame::rig

// The bytes on the wire, checked against frames written out by hand from the CiA 301 / CiA 402 tables (never
// against our own encoder's output).
#include <gtest/gtest.h>

#include <initializer_list>

#include "firmware/protocol/cia402/cia301.hpp"
#include "firmware/protocol/cia402/cia402.hpp"

namespace robogame::protocol {
namespace {

using namespace cia301;
using namespace cia402;

CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (auto b : bytes) {
    f.data[i++] = b;
  }
  return f;
}

TEST(Cia301Wire, NmtFrames) {
  EXPECT_EQ(encode_nmt(NmtCommand::kStart, 2), frame(0x000, {0x01, 0x02}));
  EXPECT_EQ(encode_nmt(NmtCommand::kStop, 3), frame(0x000, {0x02, 0x03}));
  EXPECT_EQ(encode_nmt(NmtCommand::kEnterPreOperational, 0), frame(0x000, {0x80, 0x00}));
  EXPECT_EQ(encode_nmt(NmtCommand::kResetNode, 1), frame(0x000, {0x81, 0x01}));
  EXPECT_EQ(encode_nmt(NmtCommand::kResetCommunication, 127), frame(0x000, {0x82, 0x7F}));

  auto m = decode_nmt(frame(0x000, {0x81, 0x05}));
  ASSERT_TRUE(m);
  EXPECT_EQ(m->command, NmtCommand::kResetNode);
  EXPECT_EQ(m->node, 5);
  EXPECT_FALSE(decode_nmt(frame(0x000, {0x03, 0x05})));  // no such command
  EXPECT_FALSE(decode_nmt(frame(0x000, {0x01})));        // short
  EXPECT_FALSE(decode_nmt(frame(0x001, {0x01, 0x05})));  // not the NMT id
}

TEST(Cia301Wire, SyncAndHeartbeat) {
  EXPECT_EQ(encode_sync(), frame(0x080, {}));
  EXPECT_TRUE(is_sync(frame(0x080, {0x07})));  // with counter
  EXPECT_FALSE(is_sync(frame(0x081, {})));

  EXPECT_EQ(encode_heartbeat(0x7F, NmtState::kOperational), frame(0x77F, {0x05}));
  EXPECT_EQ(encode_heartbeat(1, NmtState::kBootUp), frame(0x701, {0x00}));
  EXPECT_EQ(encode_heartbeat(3, NmtState::kPreOperational), frame(0x703, {0x7F}));
  EXPECT_EQ(encode_heartbeat(2, NmtState::kStopped), frame(0x702, {0x04}));

  auto hb = decode_heartbeat(frame(0x702, {0x7F}));
  ASSERT_TRUE(hb);
  EXPECT_EQ(hb->node, 2);
  EXPECT_EQ(hb->state, NmtState::kPreOperational);
  EXPECT_FALSE(decode_heartbeat(frame(0x702, {0x06})));  // unknown state byte
  EXPECT_FALSE(decode_heartbeat(frame(0x700, {0x05})));  // node 0 does not exist
  EXPECT_FALSE(decode_heartbeat(frame(0x702, {0x05, 0x00})));
}

TEST(Cia301Wire, Emergency) {
  Emergency e;
  e.node = 2;
  e.error_code = 0x2310;  // continuous over-current
  e.error_register = 0x03;
  e.vendor = {0xAA, 0xBB, 0xCC, 0xDD, 0xEE};
  EXPECT_EQ(encode_emcy(e), frame(0x082, {0x10, 0x23, 0x03, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE}));

  auto d = decode_emcy(frame(0x083, {0x30, 0x81, 0x11, 0, 0, 0, 0, 0}));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->node, 3);
  EXPECT_EQ(d->error_code, 0x8130);  // heartbeat error
  EXPECT_EQ(d->error_register, 0x11);
  EXPECT_FALSE(decode_emcy(frame(0x080, {0, 0, 0, 0, 0, 0, 0, 0})));  // that is SYNC's id
  EXPECT_FALSE(decode_emcy(frame(0x083, {0x30, 0x81})));
}

TEST(Cia301Wire, SdoDownloadRequestsBySize) {
  // 0x6060 = 3 (one byte): 0x2F.
  EXPECT_EQ(encode_sdo_download(1, 0x6060, 0x00, 3, 1),
            frame(0x601, {0x2F, 0x60, 0x60, 0x00, 0x03, 0, 0, 0}));
  // 0x1017 = 50 ms (two bytes): 0x2B.
  EXPECT_EQ(encode_sdo_download(2, 0x1017, 0x00, 50, 2),
            frame(0x602, {0x2B, 0x17, 0x10, 0x00, 0x32, 0, 0, 0}));
  // Three bytes: 0x27.
  EXPECT_EQ(encode_sdo_download(3, 0x2000, 0x01, 0x00ABCDEF, 3),
            frame(0x603, {0x27, 0x00, 0x20, 0x01, 0xEF, 0xCD, 0xAB, 0}));
  // 0x1016:1 = node 0x7F, 150 ms (four bytes): 0x23.
  EXPECT_EQ(encode_sdo_download(1, 0x1016, 0x01, 0x007F0096, 4),
            frame(0x601, {0x23, 0x16, 0x10, 0x01, 0x96, 0x00, 0x7F, 0x00}));
  // A value wider than the size is cut to the size.
  EXPECT_EQ(encode_sdo_download(1, 0x605A, 0x00, 0xFFFF0002, 2),
            frame(0x601, {0x2B, 0x5A, 0x60, 0x00, 0x02, 0x00, 0, 0}));
}

TEST(Cia301Wire, SdoUploadAndReplies) {
  EXPECT_EQ(encode_sdo_upload_request(1, 0x1A00, 0x01), frame(0x601, {0x40, 0x00, 0x1A, 0x01, 0, 0, 0, 0}));
  EXPECT_EQ(encode_sdo_download_ack(1, 0x6060, 0), frame(0x581, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(encode_sdo_upload_reply(2, 0x6041, 0, 0x0237, 2),
            frame(0x582, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0, 0}));
  EXPECT_EQ(encode_sdo_upload_reply(2, 0x1A00, 1, 0x60410010, 4),
            frame(0x582, {0x43, 0x00, 0x1A, 0x01, 0x10, 0x00, 0x41, 0x60}));
  EXPECT_EQ(encode_sdo_abort(false, 3, 0x6060, 0, 0x06090030),
            frame(0x583, {0x80, 0x60, 0x60, 0x00, 0x30, 0x00, 0x09, 0x06}));
  EXPECT_EQ(encode_sdo_abort(true, 3, 0x6060, 0, 0x05040000),
            frame(0x603, {0x80, 0x60, 0x60, 0x00, 0x00, 0x00, 0x04, 0x05}));
}

TEST(Cia301Wire, SdoReplyDecoding) {
  auto ack = decode_sdo_reply(frame(0x581, {0x60, 0x17, 0x10, 0x00, 0, 0, 0, 0}));
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->kind, SdoReply::Kind::kDownloadAck);
  EXPECT_EQ(ack->node, 1);
  EXPECT_EQ(ack->index, 0x1017);
  EXPECT_EQ(ack->sub, 0);

  auto up = decode_sdo_reply(frame(0x582, {0x4F, 0x61, 0x60, 0x00, 0x03, 0xEE, 0xEE, 0xEE}));
  ASSERT_TRUE(up);
  EXPECT_EQ(up->kind, SdoReply::Kind::kUploadData);
  EXPECT_EQ(up->size, 1);
  EXPECT_EQ(up->value, 3U);  // bytes past the size are not data

  auto nosize = decode_sdo_reply(frame(0x582, {0x42, 0x64, 0x60, 0x00, 0x01, 0x02, 0x03, 0x04}));
  ASSERT_TRUE(nosize);
  EXPECT_EQ(nosize->kind, SdoReply::Kind::kUploadData);
  EXPECT_EQ(nosize->size, 0);
  EXPECT_EQ(nosize->value, 0x04030201U);

  auto ab = decode_sdo_reply(frame(0x583, {0x80, 0x00, 0x16, 0x01, 0x41, 0x00, 0x04, 0x06}));
  ASSERT_TRUE(ab);
  EXPECT_EQ(ab->kind, SdoReply::Kind::kAbort);
  EXPECT_EQ(ab->abort_code, abort_code::kCannotMap);
  EXPECT_STREQ(sdo_abort_text(ab->abort_code), "object cannot be mapped to the PDO");

  auto seg = decode_sdo_reply(frame(0x583, {0x41, 0x08, 0x10, 0x00, 0x20, 0, 0, 0}));  // segmented upload
  ASSERT_TRUE(seg);
  EXPECT_EQ(seg->kind, SdoReply::Kind::kUnsupported);

  EXPECT_FALSE(decode_sdo_reply(frame(0x583, {0x60, 0x00})));
  EXPECT_FALSE(decode_sdo_reply(frame(0x603, {0x60, 0, 0, 0, 0, 0, 0, 0})));
}

TEST(Cia301Wire, SdoRequestDecoding) {
  auto dl = decode_sdo_request(frame(0x602, {0x2B, 0x17, 0x10, 0x00, 0x32, 0x00, 0xFF, 0xFF}));
  ASSERT_TRUE(dl);
  EXPECT_EQ(dl->kind, SdoRequest::Kind::kDownload);
  EXPECT_EQ(dl->node, 2);
  EXPECT_EQ(dl->index, 0x1017);
  EXPECT_EQ(dl->size, 2);
  EXPECT_EQ(dl->value, 50U);

  auto ul = decode_sdo_request(frame(0x601, {0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0}));
  ASSERT_TRUE(ul);
  EXPECT_EQ(ul->kind, SdoRequest::Kind::kUpload);
  EXPECT_EQ(ul->index, 0x6041);

  EXPECT_FALSE(decode_sdo_request(frame(0x601, {0x21, 0x00, 0x10, 0x00, 4, 0, 0, 0})));  // segmented
}

TEST(Cia402Wire, ProcessDataObjects) {
  // Enable operation, +1500 rpm: 0F 00 | DC 05 00 00.
  EXPECT_EQ(encode_rpdo1(1, Rpdo1{0x000F, 1500}), frame(0x201, {0x0F, 0x00, 0xDC, 0x05, 0x00, 0x00}));
  // Quick stop, -2 rpm: 02 00 | FE FF FF FF.
  EXPECT_EQ(encode_rpdo1(3, Rpdo1{0x0002, -2}), frame(0x203, {0x02, 0x00, 0xFE, 0xFF, 0xFF, 0xFF}));
  EXPECT_EQ(encode_tpdo1(2, Tpdo1{0x0637, -1000}), frame(0x182, {0x37, 0x06, 0x18, 0xFC, 0xFF, 0xFF}));
  EXPECT_EQ(encode_tpdo2(2, Tpdo2{0x12345678}), frame(0x282, {0x78, 0x56, 0x34, 0x12}));

  auto t1 = decode_tpdo1(1, frame(0x181, {0x27, 0x02, 0x10, 0x27, 0x00, 0x00}));
  ASSERT_TRUE(t1);
  EXPECT_EQ(t1->statusword, 0x0227);
  EXPECT_EQ(t1->velocity_actual, 10000);
  auto t2 = decode_tpdo2(1, frame(0x281, {0xFF, 0xFF, 0xFF, 0xFF}));
  ASSERT_TRUE(t2);
  EXPECT_EQ(t2->position_actual, -1);
  auto r1 = decode_rpdo1(2, frame(0x202, {0x80, 0x00, 0x00, 0x00, 0x00, 0x80}));
  ASSERT_TRUE(r1);
  EXPECT_EQ(r1->controlword, 0x0080);
  EXPECT_EQ(r1->target_velocity, INT32_MIN);

  EXPECT_FALSE(decode_tpdo1(2, frame(0x181, {0x27, 0x02, 0, 0, 0, 0})));  // another node's
  EXPECT_FALSE(decode_tpdo1(1, frame(0x181, {0x27, 0x02})));              // wrong length
  EXPECT_FALSE(decode_tpdo2(1, frame(0x281, {0, 0, 0, 0, 0, 0})));
}

TEST(Cia402Wire, MappingEntriesMatchTheObjectTable) {
  EXPECT_EQ(mapping_entry(0x6040, 0, 16), 0x60400010U);
  EXPECT_EQ(mapping_entry(0x60FF, 0, 32), 0x60FF0020U);
  EXPECT_EQ(mapping_entry(0x6041, 0, 16), 0x60410010U);
  EXPECT_EQ(mapping_entry(0x606C, 0, 32), 0x606C0020U);
  EXPECT_EQ(mapping_entry(0x6064, 0, 32), 0x60640020U);
}

}  // namespace
}  // namespace robogame::protocol

#include <gtest/gtest.h>

#include "io/can_codec.hpp"
#include "io/loopback_can.hpp"

namespace {

using fsw::io::CanFrame;
using fsw::io::LoopbackCanBus;
using fsw::io::RxStatus;
using fsw::io::TxStatus;

TEST(LoopbackCan, BroadcastToOthersNotToSelf) {
  LoopbackCanBus bus;
  CanFrame f{};
  f.id = 0x123;
  f.dlc = 2;
  f.data[0] = 0xAB;
  ASSERT_EQ(bus.endpoint(0).send(f), TxStatus::kOk);
  CanFrame r{};
  EXPECT_EQ(bus.endpoint(0).receive(&r, 0), RxStatus::kTimeout);
  for (std::size_t i = 1; i < LoopbackCanBus::kMaxEndpoints; ++i) {
    ASSERT_EQ(bus.endpoint(i).receive(&r, 0), RxStatus::kFrame);
    EXPECT_EQ(r.id, 0x123u);
    EXPECT_EQ(r.dlc, 2);
    EXPECT_EQ(r.data[0], 0xAB);
  }
}

TEST(LoopbackCan, BoundedQueueCountsOverflow) {
  LoopbackCanBus bus;
  CanFrame f{};
  f.id = 0x10;
  f.dlc = 8;
  const std::size_t n = fsw::io::LoopbackCanEndpoint::kQueueDepth + 5;
  for (std::size_t i = 0; i < n; ++i) {
    f.data[0] = static_cast<std::uint8_t>(i);
    ASSERT_EQ(bus.endpoint(0).send(f), TxStatus::kOk);
  }
  EXPECT_EQ(bus.endpoint(1).pending(), fsw::io::LoopbackCanEndpoint::kQueueDepth);
  EXPECT_EQ(bus.endpoint(1).counters().rx_dropped, 5u);
  CanFrame r{};
  ASSERT_EQ(bus.endpoint(1).receive(&r, 0), RxStatus::kFrame);
  EXPECT_EQ(r.data[0], 0) << "FIFO order, oldest kept";
}

TEST(LoopbackCan, RejectsUnsendableFrames) {
  LoopbackCanBus bus;
  CanFrame f{};
  f.id = 0x800;  // does not fit 11 bits
  EXPECT_EQ(bus.endpoint(0).send(f), TxStatus::kInvalidFrame);
  f.id = 0x100;
  f.dlc = 9;
  EXPECT_EQ(bus.endpoint(0).send(f), TxStatus::kInvalidFrame);
  f.dlc = 8;
  f.error = true;
  EXPECT_EQ(bus.endpoint(0).send(f), TxStatus::kInvalidFrame);
  EXPECT_EQ(bus.endpoint(0).counters().tx_invalid, 3u);
  f.error = false;
  f.extended = true;
  f.id = 0x1FFFFFFF;
  EXPECT_EQ(bus.endpoint(0).send(f), TxStatus::kOk);
}

TEST(LoopbackCan, LostFrameLeavesCommandSetIncomplete) {
  LoopbackCanBus bus;
  fsw::io::ThrusterCommand c{};
  c.seq = 5;
  std::array<CanFrame, fsw::interfaces::can::kThrCmdFrames> frames{};
  ASSERT_EQ(fsw::io::encode_thruster_command(c, &frames), fsw::io::CodecStatus::kOk);
  bus.drop_next(1);
  for (const auto& f : frames) {
    ASSERT_EQ(bus.endpoint(0).send(f), TxStatus::kOk);
  }
  fsw::io::ThrusterCommandAssembler asm_;
  CanFrame r{};
  int complete = 0;
  while (bus.endpoint(1).receive(&r, 0) == RxStatus::kFrame) {
    complete += asm_.accept(r) == fsw::io::ThrusterCommandAssembler::Result::kComplete ? 1 : 0;
  }
  EXPECT_EQ(complete, 0);
}

}  // namespace

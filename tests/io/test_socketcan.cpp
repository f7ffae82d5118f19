// SocketCAN tests on a real (virtual) CAN interface. They need a kernel with CAN and an
// interface named by FSW_TEST_CAN_IF (default vcan0); without either they SKIP and say why.
// tests/vm/run_in_vm.sh runs them inside a qemu guest where vcan0 exists.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <string>

#include "io/can_codec.hpp"
#include "io/socketcan_transport.hpp"

namespace {

using fsw::io::CanFrame;
using fsw::io::OpenStatus;
using fsw::io::RxStatus;
using fsw::io::SocketCanTransport;
using fsw::io::TxStatus;

std::string can_if() {
  const char* e = std::getenv("FSW_TEST_CAN_IF");
  return e != nullptr ? std::string(e) : std::string("vcan0");
}

// Inside the VM harness a missing bus is a failure, not a skip.
bool can_required() { return std::getenv("FSW_REQUIRE_CAN") != nullptr; }

class SocketCan : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fsw::io::socketcan_supported()) {
      ASSERT_FALSE(can_required()) << "FSW_REQUIRE_CAN set but the kernel has no SocketCAN";
      GTEST_SKIP() << "kernel has no SocketCAN (CONFIG_CAN/can-raw absent); "
                      "run through tests/vm/run_in_vm.sh";
    }
    const OpenStatus a = tx_.open(can_if().c_str());
    if (a == OpenStatus::kNoInterface) {
      ASSERT_FALSE(can_required()) << "FSW_REQUIRE_CAN set but " << can_if() << " is missing";
      GTEST_SKIP() << "no CAN interface '" << can_if() << "' (create it: ip link add "
                   << can_if() << " type vcan && ip link set " << can_if() << " up)";
    }
    ASSERT_EQ(a, OpenStatus::kOk) << fsw::io::to_string(a);
    ASSERT_EQ(rx_.open(can_if().c_str()), OpenStatus::kOk);
  }
  void drain() {
    CanFrame f{};
    while (rx_.receive(&f, 0) == RxStatus::kFrame) {
    }
  }
  SocketCanTransport tx_;
  SocketCanTransport rx_;
};

TEST_F(SocketCan, FrameRoundTrip) {
  drain();
  CanFrame f{};
  f.id = 0x321;
  f.dlc = 5;
  f.data = {1, 2, 3, 4, 5, 0, 0, 0};
  ASSERT_EQ(tx_.send(f), TxStatus::kOk);
  CanFrame r{};
  ASSERT_EQ(rx_.receive(&r, 1000000), RxStatus::kFrame);
  EXPECT_EQ(r.id, 0x321u);
  EXPECT_EQ(r.dlc, 5);
  EXPECT_FALSE(r.extended);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(r.data[i], f.data[i]);
  }
}

TEST_F(SocketCan, ExtendedIdSurvives) {
  drain();
  CanFrame f{};
  f.id = 0x1ABCDEF;
  f.extended = true;
  f.dlc = 8;
  ASSERT_EQ(tx_.send(f), TxStatus::kOk);
  CanFrame r{};
  ASSERT_EQ(rx_.receive(&r, 1000000), RxStatus::kFrame);
  EXPECT_TRUE(r.extended);
  EXPECT_EQ(r.id, 0x1ABCDEFu);
}

TEST_F(SocketCan, ThrusterCommandSetOverTheBus) {
  drain();
  fsw::io::ThrusterCommand c{};
  for (std::size_t i = 0; i < c.thrust_n.size(); ++i) {
    c.thrust_n[i] = 1e-3 * static_cast<double>(i + 1);
  }
  c.seq = 7;
  c.mode = fsw::interfaces::Mode::kKeep;
  std::array<CanFrame, fsw::interfaces::can::kThrCmdFrames> frames{};
  ASSERT_EQ(fsw::io::encode_thruster_command(c, &frames), fsw::io::CodecStatus::kOk);
  for (const auto& f : frames) {
    ASSERT_EQ(tx_.send(f), TxStatus::kOk);
  }
  fsw::io::ThrusterCommandAssembler asm_;
  bool complete = false;
  for (int i = 0; i < 6 && !complete; ++i) {
    CanFrame r{};
    ASSERT_EQ(rx_.receive(&r, 1000000), RxStatus::kFrame);
    complete = asm_.accept(r) == fsw::io::ThrusterCommandAssembler::Result::kComplete;
  }
  ASSERT_TRUE(complete);
  for (std::size_t i = 0; i < c.thrust_n.size(); ++i) {
    EXPECT_NEAR(asm_.command().thrust_n[i], c.thrust_n[i], 1e-8);
  }
}

TEST_F(SocketCan, OwnFramesNotReceivedAndTimeoutHonoured) {
  drain();
  CanFrame f{};
  f.id = 0x55;
  f.dlc = 1;
  ASSERT_EQ(tx_.send(f), TxStatus::kOk);
  CanFrame r{};
  EXPECT_EQ(tx_.receive(&r, 20000), RxStatus::kTimeout);
  EXPECT_EQ(rx_.receive(&r, 1000000), RxStatus::kFrame);
  EXPECT_EQ(rx_.receive(&r, 20000), RxStatus::kTimeout);
}

TEST_F(SocketCan, InvalidFramesRejectedBeforeTheWire) {
  CanFrame f{};
  f.id = 0x900;
  EXPECT_EQ(tx_.send(f), TxStatus::kInvalidFrame);
  EXPECT_EQ(tx_.counters().tx_invalid, 1u);
}

TEST_F(SocketCan, WriteToADownInterfaceIsCountedAndDoesNotBlock) {
  // Only where the interface is ours to take down: inside the VM harness.
  if (std::getenv("FSW_IN_VM") == nullptr) {
    GTEST_SKIP() << "takes " << can_if() << " down: runs only inside tests/vm/run_in_vm.sh";
  }
  const std::string down = "ip link set " + can_if() + " down";
  const std::string up = "ip link set " + can_if() + " up";
  ASSERT_EQ(std::system(down.c_str()), 0);
  CanFrame f{};
  f.id = 0x100;
  f.dlc = 8;
  const auto t0 = std::chrono::steady_clock::now();
  TxStatus s = TxStatus::kOk;
  for (int i = 0; i < 10; ++i) s = tx_.send(f);
  const auto dt = std::chrono::steady_clock::now() - t0;
  ASSERT_EQ(std::system(up.c_str()), 0);
  EXPECT_NE(s, TxStatus::kOk);
  EXPECT_EQ(tx_.counters().tx_error + tx_.counters().tx_busy, 10u);
  EXPECT_LT(std::chrono::duration<double>(dt).count(), 0.5) << "send must not block";
}

TEST(SocketCanOpen, ReportsWhyItCannotOpen) {
  SocketCanTransport t;
  const OpenStatus s = t.open("nosuchcan9");
  if (!fsw::io::socketcan_supported()) {
    EXPECT_EQ(s, OpenStatus::kNoCanSupport);
  } else {
    EXPECT_EQ(s, OpenStatus::kNoInterface);
  }
  EXPECT_EQ(t.open("this-name-is-far-too-long-for-ifnamsiz"), OpenStatus::kNameTooLong);
  CanFrame f{};
  EXPECT_EQ(t.send(f), TxStatus::kClosed);
}

}  // namespace

#include <gtest/gtest.h>

#include <string>

#include <cmath>
#include <limits>

#include "interfaces/modes.hpp"
#include "io/lcm_bus.hpp"
#include "io/lcm_can_transport.hpp"
#include "io/message_validation.hpp"

extern "C" {
#include "formation_fsw_status_t.h"
}

namespace {

using fsw::io::SensorCheck;

formation_sensor_t good_sensor() {
  formation_sensor_t m{};
  m.step = 10;
  m.dt = 1.0;
  m.t = 10.0;
  m.leader_r[0] = 7.1781363e6;
  m.leader_v[1] = 7451.8;
  m.X[0] = 7.1781363e6;
  m.X[1] = 2000.0;
  m.Xd[1] = 7451.8;
  m.u[0] = 1.0;
  return m;
}

TEST(SensorValidation, AcceptsNominal) {
  EXPECT_EQ(fsw::io::validate_sensor(good_sensor(), {}, 9), SensorCheck::kOk);
  EXPECT_EQ(fsw::io::validate_sensor(good_sensor(), {}, -1), SensorCheck::kOk);
}

TEST(SensorValidation, RejectsEachFault) {
  const fsw::io::SensorLimits lim{};
  auto m = good_sensor();
  m.Xd[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(fsw::io::validate_sensor(m, lim, 9), SensorCheck::kNotFinite);
  m = good_sensor();
  m.ud[3] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(fsw::io::validate_sensor(m, lim, 9), SensorCheck::kNotFinite);
  m = good_sensor();
  EXPECT_EQ(fsw::io::validate_sensor(m, lim, 10), SensorCheck::kStaleStep);
  m.step = -3;
  EXPECT_EQ(fsw::io::validate_sensor(m, lim, -10), SensorCheck::kStaleStep);
  m = good_sensor();
  m.dt = 0.0;
  EXPECT_EQ(fsw::io::validate_sensor(m, lim, 9), SensorCheck::kBadPeriod);
  m = good_sensor();
  m.t = 10.5;
  EXPECT_EQ(fsw::io::validate_sensor(m, lim, 9), SensorCheck::kTimeMismatch);
  m = good_sensor();
  m.u[0] = 0.9;
  EXPECT_EQ(fsw::io::validate_sensor(m, lim, 9), SensorCheck::kQuaternionNorm);
  m = good_sensor();
  m.X[0] = 6.0e6;
  m.leader_r[0] = 6.0e6;
  EXPECT_EQ(fsw::io::validate_sensor(m, lim, 9), SensorCheck::kOutOfRange);
  m = good_sensor();
  m.Xd[0] = 3e4;
  EXPECT_EQ(fsw::io::validate_sensor(m, lim, 9), SensorCheck::kOutOfRange);
  m = good_sensor();
  m.X[1] = 2e5;
  EXPECT_EQ(fsw::io::validate_sensor(m, lim, 9), SensorCheck::kSeparation);
}

// The step window: [last + 1, last + max_step_gap]; anything further is a jump, even with a
// consistent t = step * dt, and the check cannot overflow.
TEST(SensorValidation, StepWindow) {
  const fsw::io::SensorLimits lim{};
  formation_sensor_t m = good_sensor();
  const std::int64_t last = m.step - 1;
  EXPECT_EQ(fsw::io::validate_sensor(m, lim, last), SensorCheck::kOk);
  auto at = [&](std::int64_t step) {
    formation_sensor_t p = m;
    p.step = step;
    p.t = static_cast<double>(step) * p.dt;
    return fsw::io::validate_sensor(p, lim, last);
  };
  EXPECT_EQ(at(last + lim.max_step_gap), SensorCheck::kOk);
  EXPECT_EQ(at(last + lim.max_step_gap + 1), SensorCheck::kStepJump);
  EXPECT_EQ(at(last + 1000000000LL), SensorCheck::kStepJump);
  EXPECT_EQ(at(std::numeric_limits<std::int64_t>::max()), SensorCheck::kStepJump);
  EXPECT_EQ(at(last), SensorCheck::kStaleStep);
  EXPECT_EQ(fsw::io::validate_sensor(m, lim, -1), SensorCheck::kOk);  // any first step
  EXPECT_STREQ(fsw::io::to_string(SensorCheck::kStepJump), "step jump");
}

TEST(LcmBus, RefusesUrlsThatCouldLeaveTheHost) {
  EXPECT_TRUE(fsw::io::lcm_url_is_local("udpm://239.255.76.67:7667?ttl=0"));
  EXPECT_TRUE(fsw::io::lcm_url_is_local("memq://"));
  EXPECT_FALSE(fsw::io::lcm_url_is_local("udpm://239.255.76.67:7667?ttl=1"));
  EXPECT_FALSE(fsw::io::lcm_url_is_local("udpm://239.255.76.67:7667?ttl=01"));
  EXPECT_FALSE(fsw::io::lcm_url_is_local("udpm://239.255.76.67:7667"));
  EXPECT_FALSE(fsw::io::lcm_url_is_local("tcpq://localhost:7700"));
  EXPECT_FALSE(fsw::io::lcm_url_is_local(nullptr));
}

// The effective TTL is what LCM applies, a later key overriding an earlier one: every URL whose
// effective TTL is not 0 (or that LCM would read differently from us) is refused.
TEST(LcmBus, TtlGuardParsesTheQueryAsLcmDoes) {
  using fsw::io::lcm_url_is_local;
  EXPECT_FALSE(lcm_url_is_local("udpm://239.255.76.67:7667?ttl=0&ttl=1"));    // later ttl wins in LCM
  EXPECT_FALSE(lcm_url_is_local("udpm://239.255.76.67:7667?xttl=0&ttl=5"));   // "ttl=0" inside a key
  EXPECT_FALSE(lcm_url_is_local("udpm://239.255.76.67:7667?ttl=0&xttl=0"));   // unknown key
  EXPECT_FALSE(lcm_url_is_local("udpm://239.255.76.67:7667?ttl=0&ttl=0"));    // repeated key
  EXPECT_FALSE(lcm_url_is_local("udpm://239.255.76.67:7667?ttl=0&"));
  EXPECT_FALSE(lcm_url_is_local("udpm://239.255.76.67:7667?ttl= 0"));
  EXPECT_FALSE(lcm_url_is_local("udpm://239.255.76.67:7667?ttl"));
  EXPECT_FALSE(lcm_url_is_local("udpm://239.255.76.67:7667?ttl=0x0"));
  EXPECT_FALSE(lcm_url_is_local("udpm://239.255.76.67:7667?recv_buf_size=1&ttl=2"));
  EXPECT_FALSE(lcm_url_is_local("udpm://239.255.76.67:7667&ttl=1?ttl=0"));
  EXPECT_FALSE(lcm_url_is_local("memq://?ttl=1"));
  EXPECT_TRUE(lcm_url_is_local("udpm://239.255.76.67:7667?recv_buf_size=2097152&ttl=0"));
  EXPECT_TRUE(lcm_url_is_local("udpm://239.255.76.67:7667?ttl=0&recv_buf_size=2097152"));
  const std::string long_url = "udpm://239.255.76.67:7667?ttl=0" + std::string(300, '0');
  EXPECT_FALSE(lcm_url_is_local(long_url.c_str()));
  fsw::io::LcmBus bus;
  EXPECT_FALSE(bus.open("udpm://239.255.76.67:7667?ttl=1"));
}

TEST(LcmBus, SensorRoundTripInProcess) {
  fsw::io::LcmBus bus;
  ASSERT_TRUE(bus.open("memq://"));
  fsw::io::LcmInbox<formation_sensor_t, 4> inbox;
  ASSERT_TRUE(inbox.subscribe(&bus, "SIL_SENSOR", &formation_sensor_t_decode,
                              &formation_sensor_t_encoded_size));
  fsw::io::LcmOutbox<formation_sensor_t> out(&bus, "SIL_SENSOR", &formation_sensor_t_encode);
  const auto m = good_sensor();
  ASSERT_TRUE(out.publish(m));
  ASSERT_GE(bus.poll(100000), 1);
  formation_sensor_t r{};
  ASSERT_TRUE(inbox.pop(&r));
  EXPECT_EQ(r.step, m.step);
  EXPECT_EQ(r.X[1], m.X[1]);
  EXPECT_EQ(r.u[0], 1.0);
  EXPECT_FALSE(inbox.pop(&r));
}

TEST(LcmBus, WrongTypeOnChannelIsCountedNotDecoded) {
  fsw::io::LcmBus bus;
  ASSERT_TRUE(bus.open("memq://"));
  fsw::io::LcmInbox<formation_sensor_t, 4> inbox;
  ASSERT_TRUE(inbox.subscribe(&bus, "SIL_SENSOR", &formation_sensor_t_decode,
                              &formation_sensor_t_encoded_size));
  fsw::io::LcmOutbox<formation_fsw_status_t> wrong(&bus, "SIL_SENSOR", &formation_fsw_status_t_encode);
  formation_fsw_status_t s{};
  ASSERT_TRUE(wrong.publish(s));
  const std::uint8_t junk[3] = {1, 2, 3};
  ASSERT_EQ(lcm_publish(bus.handle(), "SIL_SENSOR", junk, sizeof(junk)), 0);
  (void)bus.poll(100000);
  (void)bus.poll(10000);
  formation_sensor_t r{};
  EXPECT_FALSE(inbox.pop(&r));
  EXPECT_EQ(inbox.counters().decode_errors, 2u);
}

TEST(LcmBus, InboxOverflowIsCounted) {
  fsw::io::LcmBus bus;
  ASSERT_TRUE(bus.open("memq://"));
  fsw::io::LcmInbox<formation_sensor_t, 2> inbox;
  ASSERT_TRUE(inbox.subscribe(&bus, "S", &formation_sensor_t_decode, &formation_sensor_t_encoded_size));
  fsw::io::LcmOutbox<formation_sensor_t> out(&bus, "S", &formation_sensor_t_encode);
  auto m = good_sensor();
  for (int i = 0; i < 5; ++i) {
    m.step = i;
    ASSERT_TRUE(out.publish(m));
  }
  for (int i = 0; i < 10 && inbox.counters().received < 5; ++i) {
    (void)bus.poll(10000);
  }
  EXPECT_EQ(inbox.pending(), 2u);
  EXPECT_EQ(inbox.counters().received, 5u);
  EXPECT_EQ(inbox.counters().overflows, 3u);
}

TEST(LcmCanTransport, FramesCrossBetweenNodesButNotBackToSender) {
  fsw::io::LcmBus bus;
  ASSERT_TRUE(bus.open("memq://"));
  fsw::io::LcmCanTransport a(&bus, "CAN0", 1);
  fsw::io::LcmCanTransport b(&bus, "CAN0", 2);
  ASSERT_TRUE(a.start());
  ASSERT_TRUE(b.start());
  fsw::io::CanFrame f{};
  f.id = 0x101;
  f.dlc = 8;
  f.data[3] = 0x5A;
  ASSERT_EQ(a.send(f), fsw::io::TxStatus::kOk);
  fsw::io::CanFrame r{};
  ASSERT_EQ(b.receive(&r, 100000), fsw::io::RxStatus::kFrame);
  EXPECT_EQ(r.id, 0x101u);
  EXPECT_EQ(r.data[3], 0x5A);
  EXPECT_EQ(a.receive(&r, 1000), fsw::io::RxStatus::kTimeout);
  f.extended = true;
  EXPECT_EQ(a.send(f), fsw::io::TxStatus::kInvalidFrame);
}

}  // namespace

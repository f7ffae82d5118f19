// The plant's check of the fsw statuses it reads from the bus (sim/app/status_check.hpp): the
// field ranges, each at its edge and one step past it, and the lockstep window -- ahead of the
// step waited for, a step whose block is written, a second status of a step, a status before
// its step's command set.
#include "app/status_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

namespace {

using fsw::sim::judge_status;
using fsw::sim::status_fields_valid;
using fsw::sim::StatusRefusal;
using fsw::sim::StatusRefusals;
using fsw::sim::StatusSlot;

constexpr double kDt = 0.1;
constexpr std::int64_t kCurrent = 1234;  // the step the lockstep waits for

// What the fsw sends for step k in KEEP: t = k dt as in the plant's packet.
formation_fsw_status_t status_of(std::int64_t k) {
  formation_fsw_status_t st{};
  st.step = k;
  st.t = static_cast<double>(k) * kDt;
  st.mode = 2;
  st.e1 = 0.01;
  st.e2 = -0.02;
  st.e3_deg = 0.7;
  st.force_eci[0] = 1e-3;
  st.compute_ns = 40000;
  st.sensor_accepted = 1000;
  st.mode_changes = 2;
  return st;
}

// The slot of a step waited for, its command set in, no status taken yet.
StatusSlot waiting(std::int64_t k) { return {true, k, true, false}; }

TEST(StatusCheck, TheFswsStatusOfAStepWaitedForIsTaken) {
  EXPECT_EQ(judge_status(status_of(kCurrent), kDt, kCurrent, waiting(kCurrent)), std::nullopt);
  // status_lag 1: the previous step's block is still open, its status waited for.
  EXPECT_EQ(judge_status(status_of(kCurrent - 1), kDt, kCurrent, waiting(kCurrent - 1)), std::nullopt);
}

TEST(StatusCheck, EachFieldOutOfRangeIsInvalid) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const formation_fsw_status_t good = status_of(kCurrent);
  ASSERT_TRUE(status_fields_valid(good, kDt));
  auto valid_with = [&](auto change) {
    formation_fsw_status_t st = good;
    change(st);
    return status_fields_valid(st, kDt);
  };
  // t: the step's time exactly as the plant sent it; one ulp off, or not a number, is not.
  EXPECT_FALSE(valid_with([](auto& s) { s.t = std::nextafter(s.t, 1e300); }));
  EXPECT_FALSE(valid_with([&](auto& s) { s.t = kNaN; }));
  EXPECT_FALSE(valid_with([](auto& s) { s.t = static_cast<double>(s.step + 1) * kDt; }));
  // Mode codes 0..4 (interfaces/modes.hpp), GNC status codes 0..6 (gnc/common/status.hpp).
  EXPECT_TRUE(valid_with([](auto& s) { s.mode = 4; }));
  EXPECT_FALSE(valid_with([](auto& s) { s.mode = 5; }));
  EXPECT_FALSE(valid_with([](auto& s) { s.mode = -1; }));
  EXPECT_TRUE(valid_with([](auto& s) { s.gnc_status = 6; }));
  EXPECT_FALSE(valid_with([](auto& s) { s.gnc_status = 7; }));
  EXPECT_FALSE(valid_with([](auto& s) { s.gnc_status = -1; }));
  // Every float finite and at most 1e9 in magnitude.
  EXPECT_FALSE(valid_with([&](auto& s) { s.e1 = kNaN; }));
  EXPECT_FALSE(valid_with([&](auto& s) { s.e2 = -kInf; }));
  EXPECT_FALSE(valid_with([&](auto& s) { s.e3_deg = kNaN; }));
  EXPECT_FALSE(valid_with([&](auto& s) { s.e4 = kInf; }));
  for (int i = 0; i < 3; ++i) {
    EXPECT_FALSE(valid_with([&](auto& s) { s.force_eci[i] = kNaN; })) << i;
    EXPECT_FALSE(valid_with([&](auto& s) { s.torque_body[i] = kInf; })) << i;
  }
  EXPECT_TRUE(valid_with([](auto& s) { s.force_eci[2] = -1e9; }));
  EXPECT_FALSE(valid_with([](auto& s) { s.force_eci[2] = -std::nextafter(1e9, 1e300); }));
  EXPECT_FALSE(valid_with([](auto& s) { s.e1 = 1e12; }));
  // The cycle time: 0 .. the longest step timeout (1 h).
  EXPECT_TRUE(valid_with([](auto& s) { s.compute_ns = 0; }));
  EXPECT_TRUE(valid_with([](auto& s) { s.compute_ns = 3600000000000LL; }));
  EXPECT_FALSE(valid_with([](auto& s) { s.compute_ns = 3600000000001LL; }));
  EXPECT_FALSE(valid_with([](auto& s) { s.compute_ns = -1; }));
  // Counters are never negative.
  EXPECT_FALSE(valid_with([](auto& s) { s.sensor_accepted = -1; }));
  EXPECT_FALSE(valid_with([](auto& s) { s.sensor_rejected = -1; }));
  EXPECT_FALSE(valid_with([](auto& s) { s.gnc_failures = -1; }));
  EXPECT_FALSE(valid_with([](auto& s) { s.saturations = -1; }));
  EXPECT_FALSE(valid_with([](auto& s) { s.can_tx_errors = -1; }));
  EXPECT_FALSE(valid_with([](auto& s) { s.overruns = -1; }));
  EXPECT_FALSE(valid_with([](auto& s) { s.mode_changes = std::numeric_limits<std::int32_t>::min(); }));
  EXPECT_FALSE(valid_with([](auto& s) { s.rx_errors = -1; }));
  // The field check comes first: a broken status of the step waited for is invalid, never taken.
  formation_fsw_status_t nan = good;
  nan.e1 = kNaN;
  EXPECT_EQ(judge_status(nan, kDt, kCurrent, waiting(kCurrent)), StatusRefusal::kInvalid);
}

TEST(StatusCheck, OnlyTheStepsWaitedForAreTakenOncePerStepAfterTheirCommandSet) {
  // Ahead: the fsw has no packet past the one being waited for.
  EXPECT_EQ(judge_status(status_of(kCurrent + 1), kDt, kCurrent, waiting(kCurrent + 1)), StatusRefusal::kAhead);
  EXPECT_EQ(judge_status(status_of(kCurrent + 1000000), kDt, kCurrent, waiting(kCurrent)), StatusRefusal::kAhead);
  const std::int64_t far = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(judge_status(status_of(far), kDt, kCurrent, waiting(far)), StatusRefusal::kAhead);
  // Stale: the step's block is written (status_lag 0: the previous step's already is), or the
  // ring slot holds another step (three or more back).
  EXPECT_EQ(judge_status(status_of(kCurrent - 1), kDt, kCurrent, {false, kCurrent - 1, true, false}),
            StatusRefusal::kStale);
  EXPECT_EQ(judge_status(status_of(kCurrent - 3), kDt, kCurrent, waiting(kCurrent)), StatusRefusal::kStale);
  const std::int64_t oldest = std::numeric_limits<std::int64_t>::min();
  EXPECT_EQ(judge_status(status_of(oldest), kDt, kCurrent, waiting(kCurrent - 1)), StatusRefusal::kStale);
  // Duplicate: a second status of a step, whatever it says.
  EXPECT_EQ(judge_status(status_of(kCurrent), kDt, kCurrent, {true, kCurrent, true, true}), StatusRefusal::kDuplicate);
  EXPECT_EQ(judge_status(status_of(kCurrent - 1), kDt, kCurrent, {true, kCurrent - 1, true, true}),
            StatusRefusal::kDuplicate);
  // Before its step's command set (the fsw sends the status after the frames): not taken.
  EXPECT_EQ(judge_status(status_of(kCurrent), kDt, kCurrent, {true, kCurrent, false, false}),
            StatusRefusal::kNoCommandSet);
}

TEST(StatusCheck, RefusalsAreCountedPerReasonWithTheirTotal) {
  StatusRefusals r;
  EXPECT_EQ(r.total(), 0);
  r.count(StatusRefusal::kAhead);
  r.count(StatusRefusal::kAhead);
  r.count(StatusRefusal::kDuplicate);
  r.set(StatusRefusal::kMalformed, 4);
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["total"], 7);
  EXPECT_EQ(j["ahead"], 2);
  EXPECT_EQ(j["duplicate"], 1);
  EXPECT_EQ(j["malformed"], 4);
  EXPECT_EQ(j["invalid"], 0);
  EXPECT_EQ(j.size(), static_cast<std::size_t>(StatusRefusal::kCount) + 1);
  EXPECT_EQ(r.line(), "invalid 0, ahead 2, stale 0, duplicate 1, no_command_set 0, lost 0, malformed 4, overflow 0");
}

}  // namespace

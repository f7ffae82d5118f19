// lcm-round-trip: the floor of a lockstep step -- one message out and one back between two
// processes over LCM udpm, nothing else. `--role echo` answers every ping on the fsw side's URL;
// `--role ping` sends a sensor-packet-sized message, waits for the answer, and prints the round
// trip's p50 / p99 / mean (us) as one JSON line. Same URLs and message sizes as the SIL: the
// answer is status-sized; with `--replies 2` (both roles) the echo answers with a CAN-burst-sized
// message and then a status-sized one, what a lockstep step sends back, and the ping waits for
// both.
#include <lcm/lcm.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "io/lcm_bus.hpp"

extern "C" {
#include "formation_can_burst_t.h"
#include "formation_fsw_status_t.h"
#include "formation_sensor_t.h"
}

namespace {

using Clock = std::chrono::steady_clock;

struct State {
  lcm_t* reply_to = nullptr;
  std::vector<std::uint8_t> burst;  // sent first when not empty (--replies 2)
  std::vector<std::uint8_t> reply;
  long received = 0;
};

void on_ping(const lcm_recv_buf_t* rb, const char*, void* user) {
  auto* s = static_cast<State*>(user);
  (void)rb;
  ++s->received;
  if (s->reply_to != nullptr) {
    if (!s->burst.empty()) {
      lcm_publish(s->reply_to, "RT_PONG", s->burst.data(), static_cast<unsigned>(s->burst.size()));
    }
    lcm_publish(s->reply_to, "RT_PONG", s->reply.data(), static_cast<unsigned>(s->reply.size()));
  }
}

void on_pong(const lcm_recv_buf_t*, const char*, void* user) { ++static_cast<State*>(user)->received; }

double pct(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lcm-round-trip: bare LCM round trip between two processes (the floor of a lockstep step)"};
  std::string role = "ping";
  int count = 20000;
  double idle_s = 30.0;
  app.add_option("--role", role, "ping (measures) or echo (answers)")->check(CLI::IsMember({"ping", "echo"}));
  app.add_option("--count", count, "round trips to measure")->check(CLI::Range(10, 10000000));
  app.add_option("--idle-exit", idle_s, "echo: exit after this long without a ping (s)");
  int replies = 1;
  app.add_option("--replies", replies, "answers per ping: 1 (status-sized) or 2 (CAN-burst-sized, then status-sized)")
      ->check(CLI::Range(1, 2));
  CLI11_PARSE(app, argc, argv);

  fsw::io::LcmBus to_fsw, from_fsw;  // the SIL's two URLs: plant -> fsw, fsw -> plant
  if (!to_fsw.open(fsw::io::kDefaultLcmUrl) || !from_fsw.open(fsw::io::kDefaultFswOutUrl)) {
    std::fprintf(stderr, "lcm-round-trip: cannot open LCM\n");
    return 2;
  }
  formation_sensor_t sensor{};
  formation_fsw_status_t status{};
  State st;
  if (role == "echo") {
    st.reply.resize(static_cast<std::size_t>(formation_fsw_status_t_encoded_size(&status)));
    formation_fsw_status_t_encode(st.reply.data(), 0, static_cast<int>(st.reply.size()), &status);
    if (replies == 2) {
      formation_can_burst_t burst{};
      st.burst.resize(static_cast<std::size_t>(formation_can_burst_t_encoded_size(&burst)));
      formation_can_burst_t_encode(st.burst.data(), 0, static_cast<int>(st.burst.size()), &burst);
    }
    st.reply_to = from_fsw.handle();
    lcm_subscribe(to_fsw.handle(), "RT_PING", &on_ping, &st);
    auto last = Clock::now();
    while (std::chrono::duration<double>(Clock::now() - last).count() < idle_s) {
      const long before = st.received;
      (void)to_fsw.poll(100000);
      if (st.received != before) last = Clock::now();
    }
    return 0;
  }
  std::vector<std::uint8_t> ping(static_cast<std::size_t>(formation_sensor_t_encoded_size(&sensor)));
  formation_sensor_t_encode(ping.data(), 0, static_cast<int>(ping.size()), &sensor);
  lcm_subscribe(from_fsw.handle(), "RT_PONG", &on_pong, &st);
  std::vector<double> rt;
  rt.reserve(static_cast<std::size_t>(count));
  // Warm-up until the echo answers (it may still be starting), then the measured round trips.
  long lost = 0;
  for (int i = -200; i < count; ++i) {
    const long before = st.received;
    const auto t0 = Clock::now();
    lcm_publish(to_fsw.handle(), "RT_PING", ping.data(), static_cast<unsigned>(ping.size()));
    while (st.received < before + replies && Clock::now() - t0 < std::chrono::milliseconds(500)) {
      (void)from_fsw.poll(2000);
    }
    if (st.received < before + replies) {
      ++lost;
      if (i >= 0) --i;
      if (lost > 50) {
        std::fprintf(stderr, "lcm-round-trip: no echo\n");
        return 3;
      }
      continue;
    }
    if (i >= 0) rt.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  double mean = 0.0;
  for (double v : rt) mean += v;
  mean /= static_cast<double>(rt.size());
  std::printf("{\"round_trips\": %zu, \"replies\": %d, \"p50_us\": %.2f, \"p99_us\": %.2f, \"mean_us\": %.2f}\n",
              rt.size(), replies, pct(rt, 0.5), pct(rt, 0.99), mean);
  return 0;
}

// ground-test-flood: a bounded flood of forged telecommands (bad MAC), written as fast as
// Cyclone takes them (batched), so that it outruns the flight bridge thread (which also verifies each
// and writes two acks) and overflows the flight command reader's 512-sample limit. The
// writer is reliable and KEEP_ALL, so that every write that returned OK is a sample the
// flight side must either answer or count (security_scenarios.py flood). Waits until every
// sample is acknowledged by the flight reader (dds_wait_for_acks) before it reports.
// --vary-spacecraft: the i-th command is addressed to spacecraft --spacecraft + 1 + i (none of
// them the flight side's), so that each would be a new instance if the topic were keyed by it.
// Prints one JSON line: {"sent": N, "failed": F, "acked": true|false, "seconds": S}.
#include <CLI/CLI.hpp>
#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "formation_ground.h"
#include "io/dds/topics.hpp"

int main(int argc, char** argv) {
  CLI::App app{"ground-test-flood: a bounded flood of forged telecommands"};
  int count = 5000;
  std::uint32_t spacecraft = 1;
  std::uint32_t key_id = 1;
  std::uint64_t cmd_base = 1000000;
  std::uint64_t seq_base = 1;
  double match_timeout = 20.0;
  bool vary_spacecraft = false;
  app.add_option("--count", count, "commands to write")->check(CLI::Range(1, 100000));
  app.add_option("--spacecraft", spacecraft, "spacecraft id");
  app.add_option("--key-id", key_id, "key id the forgeries claim");
  app.add_option("--cmd-base", cmd_base, "first cmd_id");
  app.add_option("--seq-base", seq_base, "first sequence number");
  app.add_option("--match-timeout", match_timeout, "seconds to wait for the flight reader");
  app.add_flag("--vary-spacecraft", vary_spacecraft, "address each command to another spacecraft id");
  CLI11_PARSE(app, argc, argv);

  const dds_entity_t pp = dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr);
  if (pp < 0) {
    std::fprintf(stderr, "ground-test-flood: cannot create the participant\n");
    return 3;
  }
  const dds_entity_t topic = dds_create_topic(pp, &formation_ground_Telecommand_desc, fsw::io::dds::kCommandTopic, nullptr, nullptr);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t wr = dds_create_writer(pp, topic, q, nullptr);
  dds_delete_qos(q);
  if (topic < 0 || wr < 0) {
    std::fprintf(stderr, "ground-test-flood: cannot create the writer\n");
    dds_delete(pp);
    return 3;
  }
  const auto match_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(match_timeout);
  dds_publication_matched_status_t m{};
  while (dds_get_publication_matched_status(wr, &m) == DDS_RETCODE_OK && m.current_count == 0 &&
         std::chrono::steady_clock::now() < match_end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (m.current_count == 0) {
    std::fprintf(stderr, "ground-test-flood: no flight command reader matched\n");
    dds_delete(pp);
    return 4;
  }
  formation_ground_Telecommand c{};
  c.spacecraft_id = spacecraft;
  c.kind = 2;  // SET_RHO0 9000 m: refused "bad MAC"
  c.args[0] = 9000.0;
  c.key_id = key_id;
  std::snprintf(c.origin, sizeof c.origin, "flood");
  for (auto& b : c.mac) b = 7;
  int sent = 0;
  int failed = 0;
  // Batched: samples leave in large packets (flushed every 64), many per millisecond.
  dds_write_set_batch(true);
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < count; ++i) {
    c.cmd_id = cmd_base + static_cast<std::uint64_t>(i);
    c.seq = seq_base + static_cast<std::uint64_t>(i);
    if (vary_spacecraft) c.spacecraft_id = spacecraft + 1 + static_cast<std::uint32_t>(i);
    if (dds_write(wr, &c) == DDS_RETCODE_OK) {
      ++sent;
    } else {
      ++failed;
    }
    if (i % 64 == 63) dds_write_flush(wr);
  }
  dds_write_flush(wr);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool acked = dds_wait_for_acks(wr, DDS_SECS(60)) == DDS_RETCODE_OK;
  std::printf("{\"sent\": %d, \"failed\": %d, \"acked\": %s, \"seconds\": %.4f}\n", sent, failed, acked ? "true" : "false",
              seconds);
  std::fflush(stdout);
  dds_delete(pp);
  return 0;
}

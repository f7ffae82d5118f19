#include "link/ground_link.hpp"

#include <dds/dds.h>

#include <thread>

#include "io/dds/dds_bridge.hpp"
#include "io/dds/topics.hpp"

namespace ground {

namespace fd = fsw::io::dds;

GroundLink::~GroundLink() { close(); }

void GroundLink::watch_crl(const std::string& path, std::int64_t period_ns) {
  crl_ = fd::CrlWatch(path, period_ns);
}

// Spacecraft id's subscriber (its partition) and readers of the three topics.
bool GroundLink::open_spacecraft(std::uint32_t id, dds_entity_t tlm, dds_entity_t evt, dds_entity_t ack) {
  const dds_entity_t sub = fd::create_spacecraft_subscriber(participant_, id);
  if (sub < 0) return false;
  auto reader = [sub](dds_entity_t topic, fd::Endpoint e) {
    dds_qos_t* q = fd::make_qos(e);
    const dds_entity_t r = dds_create_reader(sub, topic, q, nullptr);
    dds_delete_qos(q);
    return r;
  };
  Partition p;
  p.id = id;
  p.tlm_reader = reader(tlm, fd::Endpoint::kTelemetryReader);
  p.evt_reader = reader(evt, fd::Endpoint::kEventReader);
  p.ack_reader = reader(ack, fd::Endpoint::kAckReader);
  if (p.tlm_reader < 0 || p.evt_reader < 0 || p.ack_reader < 0) return false;
  partitions_.push_back(p);
  return true;
}

bool GroundLink::open(std::uint32_t domain_id, const std::vector<std::uint32_t>& fleet, std::string* error) {
  domain_id_ = domain_id;
  fleet_ = fleet;
  if (fleet.empty() || fleet.size() > kMaxFollowers) {
    *error = "the link reads 1 to " + std::to_string(kMaxFollowers) + " spacecraft partitions";
    return false;
  }
  crl_.loaded(fd::monotonic_now_ns());  // before: a change while opening is seen at the next check
  participant_ = dds_create_participant(domain_id, nullptr, nullptr);
  if (participant_ < 0) {
    *error = std::string("cannot create DDS participant: ") + dds_strretcode(participant_);
    participant_ = 0;
    return false;
  }
  const dds_entity_t tlm = dds_create_topic(participant_, &formation_ground_Telemetry_desc, fd::kTelemetryTopic, nullptr, nullptr);
  const dds_entity_t evt = dds_create_topic(participant_, &formation_ground_Event_desc, fd::kEventTopic, nullptr, nullptr);
  const dds_entity_t cmd = dds_create_topic(participant_, &formation_ground_Telecommand_desc, fd::kCommandTopic, nullptr, nullptr);
  const dds_entity_t ack = dds_create_topic(participant_, &formation_ground_CommandAck_desc, fd::kAckTopic, nullptr, nullptr);
  // A viewer under DDS Security may not even create the command topic: then read-only.
  if (tlm < 0 || evt < 0 || ack < 0) {
    *error = "cannot create DDS topics (with DDS Security: do this participant's permissions allow them?)";
    close();
    return false;
  }
  for (const std::uint32_t id : fleet) {
    if (!open_spacecraft(id, tlm, evt, ack)) {
      char name[fd::kPartitionNameSize];
      fd::spacecraft_partition(id, name);
      *error = std::string("cannot create DDS readers in partition ") + name +
               " (with DDS Security: do this participant's permissions allow subscribing there?)";
      close();
      return false;
    }
  }
  // Under DDS Security a viewer's permissions do not allow publishing commands: the writer is
  // refused and the console runs read-only.
  dds_qos_t* q = fd::make_qos(fd::Endpoint::kCommandWriter);
  cmd_writer_ = cmd < 0 ? cmd : dds_create_writer(participant_, cmd, q, nullptr);
  dds_delete_qos(q);
  if (cmd_writer_ < 0) {
    cmd_writer_ = 0;
  } else {
    dds_set_status_mask(cmd_writer_, DDS_PUBLICATION_MATCHED_STATUS);
  }
  waitset_ = dds_create_waitset(participant_);
  for (const Partition& p : partitions_) {
    for (dds_entity_t r : {p.tlm_reader, p.evt_reader, p.ack_reader}) {
      const dds_entity_t rc = dds_create_readcondition(r, DDS_ANY_STATE);
      dds_waitset_attach(waitset_, rc, r);
    }
  }
  return true;
}

void GroundLink::close() {
  if (participant_ > 0) {
    dds_delete(participant_);
  }
  participant_ = cmd_writer_ = waitset_ = 0;
  partitions_.clear();
}

namespace {
template <typename T, typename F>
int take_all(dds_entity_t reader, const F& handler) {
  constexpr int kBatch = 32;
  T samples[kBatch];
  void* ptrs[kBatch];
  dds_sample_info_t infos[kBatch];
  for (int i = 0; i < kBatch; ++i) ptrs[i] = &samples[i];
  int total = 0;
  for (int round = 0; round < 64; ++round) {
    const dds_return_t n = dds_take(reader, ptrs, infos, kBatch, kBatch);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (infos[i].valid_data) {
        handler(samples[i]);
        ++total;
      }
    }
    if (n < kBatch) break;
  }
  return total;
}
}  // namespace

// Cyclone's authentication plugin reads the CRL only when a participant is created.
void GroundLink::check_crl() {
  if (!crl_.changed(fd::monotonic_now_ns())) return;
  rejected_before_ = rejections();  // the new readers count from zero
  close();
  std::string error;
  if (open(domain_id_, fleet_, &error)) {
    ++crl_reloads_;
  } else {
    crl_.reload_failed();
    ++crl_reload_failures_;
    crl_reload_error_ = error;
  }
}

int GroundLink::poll(const std::function<void(const Telemetry&)>& on_tlm,
                     const std::function<void(const Event&)>& on_evt,
                     const std::function<void(const CommandAck&)>& on_ack) {
  int n = take_everything(on_tlm, on_evt, on_ack);
  // After the take: a reopen for a changed CRL drops the readers, so what they had already
  // received is handed on first, never lost with them.
  check_crl();
  return n;
}

int GroundLink::take_everything(const std::function<void(const Telemetry&)>& on_tlm,
                                const std::function<void(const Event&)>& on_evt,
                                const std::function<void(const CommandAck&)>& on_ack) {
  if (participant_ <= 0) return 0;
  int n = 0;
  for (const Partition& p : partitions_) {
    // Read in K's partition, so it must be K's: anything else is refused and counted.
    auto own = [&p](std::uint64_t* mismatched, const auto& handler) {
      return [&p, mismatched, &handler](const auto& sample) {
        if (sample.spacecraft_id == p.id) {
          handler(sample);
        } else {
          ++*mismatched;
        }
      };
    };
    n += take_all<Telemetry>(p.tlm_reader, own(&mismatched_.telemetry, on_tlm));
    n += take_all<Event>(p.evt_reader, own(&mismatched_.events, on_evt));
    n += take_all<CommandAck>(p.ack_reader, own(&mismatched_.acks, on_ack));
  }
  return n;
}

void GroundLink::wait(int timeout_ms) {
  if (waitset_ <= 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));  // closed: no busy loop
    return;
  }
  dds_attach_t triggered[4];
  dds_waitset_wait(waitset_, triggered, 4, DDS_MSECS(timeout_ms));
}

int GroundLink::command_readers() const {
  if (cmd_writer_ <= 0) return 0;
  dds_publication_matched_status_t st{};
  if (dds_get_publication_matched_status(cmd_writer_, &st) < 0) return 0;
  return static_cast<int>(st.current_count);
}

bool GroundLink::send(const formation_ground_Telecommand& cmd) {
  return cmd_writer_ > 0 && dds_write(cmd_writer_, &cmd) >= 0;
}

ReaderRejections GroundLink::rejections() const {
  auto rejected = [](dds_entity_t r) -> std::uint64_t {
    dds_sample_rejected_status_t st{};
    return r > 0 && dds_get_sample_rejected_status(r, &st) == DDS_RETCODE_OK ? st.total_count : 0;
  };
  ReaderRejections sum = rejected_before_;
  for (const Partition& p : partitions_) {
    sum.telemetry += rejected(p.tlm_reader);
    sum.events += rejected(p.evt_reader);
    sum.acks += rejected(p.ack_reader);
  }
  return sum;
}

}  // namespace ground

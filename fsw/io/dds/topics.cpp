#include "io/dds/topics.hpp"

#include <cstdio>

namespace fsw::io::dds {

namespace {

// Transient-local history for late joiners. Cyclone keeps a transient-local writer's history
// at the depth of the durability-service history (default: keep-last 1), not of the history
// QoS, so it is set explicitly, with the same bounds.
void keep_for_late_joiners(dds_qos_t* q, int depth, int max_instances) {
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, depth, depth * max_instances, max_instances, depth);
}

// Keep-last `depth` per instance, at most `max_instances` instances.
void keep_last(dds_qos_t* q, int depth, int max_instances) {
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_resource_limits(q, depth * max_instances, max_instances, depth);
}

// KEEP_ALL, bounded: at the limit Cyclone refuses a sample (SAMPLE_REJECTED, counted by the
// reader's owner) and, the topic being reliable, delivers it again later, where KEEP_LAST would
// overwrite the oldest unseen one silently (Cyclone 0.10 raises no status for that). Keyless
// topics: one instance, whatever ids a forger writes.
void keep_all_bounded(dds_qos_t* q, int max_samples) {
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(q, max_samples, 1, max_samples);
}

// A publisher or subscriber whose QoS has the one partition of spacecraft_id.
dds_entity_t partitioned(dds_entity_t participant, std::uint32_t spacecraft_id, bool publisher) {
  char name[kPartitionNameSize];
  spacecraft_partition(spacecraft_id, name);
  dds_qos_t* q = dds_create_qos();
  dds_qset_partition1(q, name);
  const dds_entity_t e = publisher ? dds_create_publisher(participant, q, nullptr) : dds_create_subscriber(participant, q, nullptr);
  dds_delete_qos(q);
  return e;
}

}  // namespace

void spacecraft_partition(std::uint32_t spacecraft_id, char (&out)[kPartitionNameSize]) noexcept {
  std::snprintf(out, sizeof out, "%s%u", kSpacecraftPartitionPrefix, static_cast<unsigned>(spacecraft_id));
}

dds_entity_t create_spacecraft_publisher(dds_entity_t participant, std::uint32_t spacecraft_id) {
  return partitioned(participant, spacecraft_id, true);
}

dds_entity_t create_spacecraft_subscriber(dds_entity_t participant, std::uint32_t spacecraft_id) {
  return partitioned(participant, spacecraft_id, false);
}

dds_qos_t* make_qos(Endpoint e) {
  dds_qos_t* q = dds_create_qos();
  switch (e) {
    case Endpoint::kTelemetryWriter:
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      keep_last(q, 1, 1);
      break;
    case Endpoint::kTelemetryReader:  // best effort: a refused sample is dropped (and counted)
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      keep_last(q, 64, 1);
      break;
    case Endpoint::kEventWriter:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      keep_last(q, kEventHistory, 1);
      keep_for_late_joiners(q, kEventHistory, 1);
      break;
    case Endpoint::kEventReader:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      keep_all_bounded(q, kEventReaderHistory);
      break;
    case Endpoint::kAckWriter:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      keep_last(q, kAckHistory, kAckLanes);
      keep_for_late_joiners(q, kAckHistory, kAckLanes);
      break;
    case Endpoint::kAckReader:
      // One spacecraft partition: its fsw's kAckLanes instances; a further instance (a forger
      // in that partition: without DDS Security, or holding that fsw's credentials) is refused
      // (counted) and delivered again later.
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      keep_last(q, kAckHistory, kAckLanes);
      break;
    case Endpoint::kCommandWriter:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      keep_last(q, kCommandHistory, 1);
      break;
    case Endpoint::kCommandReader:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      keep_all_bounded(q, kCommandReaderHistory);
      break;
  }
  return q;
}

}  // namespace fsw::io::dds

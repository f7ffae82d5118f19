#include "io/dds/topics.hpp"

namespace fsw::io::dds {

dds_qos_t* make_qos(Endpoint e) {
  dds_qos_t* q = dds_create_qos();
  switch (e) {
    case Endpoint::kTelemetryWriter:
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      break;
    case Endpoint::kTelemetryReader:
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 64);
      break;
    case Endpoint::kEventWriter:
    case Endpoint::kEventReader:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, kEventHistory);
      // Cyclone keeps a transient-local writer's history for late joiners at the depth of the
      // durability-service history (default: keep-last 1), not of the history QoS.
      dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, kEventHistory, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
      break;
    case Endpoint::kAckWriter:
    case Endpoint::kAckReader:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, kAckHistory);
      dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, kAckHistory, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
      break;
    case Endpoint::kCommandWriter:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, kCommandHistory);
      break;
    case Endpoint::kCommandReader:
      // KEEP_ALL, bounded: at the limit Cyclone refuses a sample (SAMPLE_REJECTED, counted) and
      // delivers it again later, where KEEP_LAST would overwrite the oldest unseen one silently
      // (Cyclone 0.10 raises no status for that). Instances (spacecraft ids) are not limited:
      // a refused new instance would be retried for ever.
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
      dds_qset_resource_limits(q, kCommandReaderHistory, DDS_LENGTH_UNLIMITED, kCommandReaderHistory);
      break;
  }
  return q;
}

}  // namespace fsw::io::dds

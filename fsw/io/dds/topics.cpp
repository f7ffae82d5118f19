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
      break;
    case Endpoint::kAckWriter:
    case Endpoint::kAckReader:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, kAckHistory);
      break;
    case Endpoint::kCommandWriter:
    case Endpoint::kCommandReader:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, kCommandHistory);
      break;
  }
  return q;
}

}  // namespace fsw::io::dds

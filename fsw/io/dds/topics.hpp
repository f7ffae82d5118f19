// Topic names and QoS shared by the flight bridge and the ground tools (one definition, so the
// two sides always match). See docs/ground.md for the table.
#pragma once

#include <dds/dds.h>

namespace fsw::io::dds {

inline constexpr const char* kTelemetryTopic = "formation/telemetry";
inline constexpr const char* kEventTopic = "formation/events";
inline constexpr const char* kCommandTopic = "formation/commands";
inline constexpr const char* kAckTopic = "formation/acks";

inline constexpr int kEventHistory = 64;     // events a late joiner gets (per spacecraft)
inline constexpr int kAckHistory = 8;        // stages kept per command instance
inline constexpr int kCommandHistory = 16;
// The flight reader keeps every sample up to this many (KEEP_ALL with resource limits): a
// flood beyond it is refused at the reader, counted, and delivered again later, never
// overwritten unseen (docs/ground.md "A command flood").
inline constexpr int kCommandReaderHistory = 512;

enum class Endpoint { kTelemetryWriter, kTelemetryReader, kEventWriter, kEventReader,
                      kCommandWriter, kCommandReader, kAckWriter, kAckReader };

// Returns a new QoS object (caller deletes it with dds_delete_qos):
//   telemetry: best-effort, volatile, keep-last 1 (writer) / keep-last 64 (reader)
//   events, acks: reliable, transient-local, keep-last kEventHistory / kAckHistory
//   commands: reliable, volatile, keep-last kCommandHistory (writer) / keep-all, at most
//             kCommandReaderHistory samples (the flight reader)
dds_qos_t* make_qos(Endpoint e);

}  // namespace fsw::io::dds

// Topic names and QoS shared by the flight bridge and the ground tools (one definition, so the
// two sides always match). See docs/ground.md for the table.
#pragma once

#include <cstddef>
#include <cstdint>

#include <dds/dds.h>

#include "interfaces/fleet_size.hpp"

namespace fsw::io::dds {

inline constexpr const char* kTelemetryTopic = "formation/telemetry";
inline constexpr const char* kEventTopic = "formation/events";
inline constexpr const char* kCommandTopic = "formation/commands";
inline constexpr const char* kAckTopic = "formation/acks";

// Spacecraft K's telemetry, events and acks are written in the DDS partition "spacecraft-K"
// (kSpacecraftPartitionPrefix + the decimal id) and read there; the signed DDS Security
// permissions of fsw<K> (ground/security/make-credentials) grant publishing in that partition
// only, so no other fsw's participant can write samples a console takes as spacecraft K's
// (docs/ground.md "What binds a spacecraft to its id"). Commands stay in the default partition.
inline constexpr const char* kSpacecraftPartitionPrefix = "spacecraft-";
inline constexpr std::size_t kPartitionNameSize = 24;  // "spacecraft-" + up to 10 digits + NUL
// Writes "spacecraft-K" into out (NUL-terminated, never longer than kPartitionNameSize).
void spacecraft_partition(std::uint32_t spacecraft_id, char (&out)[kPartitionNameSize]) noexcept;
// A publisher (fsw) or subscriber (ground) of participant in spacecraft K's partition; < 0 is
// the DDS error (under DDS Security: DDS_RETCODE_NOT_ALLOWED_BY_SECURITY comes when a writer or
// reader is created in it without permission).
dds_entity_t create_spacecraft_publisher(dds_entity_t participant, std::uint32_t spacecraft_id);
dds_entity_t create_spacecraft_subscriber(dds_entity_t participant, std::uint32_t spacecraft_id);

// Followers one ground participant reads: the fleet's maximum (interfaces/fleet_size.hpp).
inline constexpr std::size_t kMaxFollowers = interfaces::kMaxFollowers;

inline constexpr int kEventHistory = 64;     // events a late joiner gets (per spacecraft)
inline constexpr int kAckHistory = 8;        // stages kept per ack lane
inline constexpr int kCommandHistory = 16;
// The flight reader keeps every sample up to this many (KEEP_ALL with resource limits): a
// flood beyond it is refused at the reader, counted, and delivered again later, never
// overwritten unseen (docs/ground.md "A command flood").
inline constexpr int kCommandReaderHistory = 512;
// Ack lanes (the key of CommandAck besides the spacecraft id): each verified command gets a
// lane of its own, round-robin over kAckLanesVerified, so the last 64 verified commands keep
// their stages for late joiners whatever a flood does; commands the bridge refuses itself
// (malformed, not authentic) share kAckLanesRefused lanes, round-robin. One fsw thus writes at
// most kAckLanes instances, however many command ids it sees (docs/ground.md "Bounded DDS
// resources").
inline constexpr int kAckLanesVerified = 64;
inline constexpr int kAckLanesRefused = 16;
inline constexpr int kAckLanes = kAckLanesVerified + kAckLanesRefused;
// A ground reader's events: one follower's late-joiner history (the ground has a reader per
// spacecraft partition).
inline constexpr int kEventReaderHistory = kEventHistory;

enum class Endpoint { kTelemetryWriter, kTelemetryReader, kEventWriter, kEventReader,
                      kCommandWriter, kCommandReader, kAckWriter, kAckReader };

// Returns a new QoS object (caller deletes it with dds_delete_qos). Every endpoint has bounded
// resource limits (Cyclone 0.10 enforces them on readers; on writers they only declare the
// bound that the writer's key space keeps):
//   telemetry: best-effort, volatile, keep-last 1 (writer) / keep-last 64 (reader)
//   events: reliable, transient-local, keep-last kEventHistory (writer) / keep-all, at most
//           kEventReaderHistory samples (reader)
//   acks: reliable, transient-local, keep-last kAckHistory per lane; kAckLanes instances
//         (writer; and the reader of one spacecraft partition)
//   commands: reliable, volatile, keep-last kCommandHistory (writer) / keep-all, at most
//             kCommandReaderHistory samples (the flight reader)
dds_qos_t* make_qos(Endpoint e);

}  // namespace fsw::io::dds

// The LCM channel names and CAN bus of one follower, from its spacecraft id, so that in a fleet
// no fsw decodes another's packets. The default id (1) keeps the single-follower names
// (SIL_SENSOR, FSW_STATUS, CAN0, vcan0), so old command lines work unchanged; id K != 1 gets
// SIL_SENSOR_K, FSW_STATUS_K, CAN_K and vcanK, and its sensor packets come on a UDP port of its
// own (sensor_url: port kFleetSensorPortBase + K), so that an fsw is not even woken by the
// others' packets (one group for all would cost N^2 datagram deliveries a step). The names live
// in fixed buffers (no heap).
#pragma once

#include <cstdint>
#include <cstdio>

namespace fsw::io {

inline constexpr std::uint32_t kDefaultSpacecraftId = 1;
inline constexpr std::uint32_t kMaxSpacecraftId = 999;  // keeps every name within its buffer
inline constexpr std::uint32_t kFleetSensorPortBase = 7700;

struct FollowerChannels {
  char sensor[24] = "SIL_SENSOR";
  char status[24] = "FSW_STATUS";
  char can[24] = "CAN0";     // the CAN bus carried over LCM
  char vcan[24] = "vcan0";   // the SocketCAN interface where the kernel has vcan
  char sensor_url[64] = "udpm://239.255.76.67:7667?ttl=0";  // = kDefaultLcmUrl (lcm_bus.hpp)
};

// Names of spacecraft `id` (1..kMaxSpacecraftId; other values are the caller's error to check).
inline FollowerChannels follower_channels(std::uint32_t id) {
  FollowerChannels c;
  if (id == kDefaultSpacecraftId) return c;
  std::snprintf(c.sensor, sizeof c.sensor, "SIL_SENSOR_%u", id);
  std::snprintf(c.status, sizeof c.status, "FSW_STATUS_%u", id);
  std::snprintf(c.can, sizeof c.can, "CAN_%u", id);
  std::snprintf(c.vcan, sizeof c.vcan, "vcan%u", id);
  std::snprintf(c.sensor_url, sizeof c.sensor_url, "udpm://239.255.76.67:%u?ttl=0", kFleetSensorPortBase + id);
  return c;
}

}  // namespace fsw::io

// Opening the SIL transports, shared by fsw and sim: the two LCM buses (inbound, outbound; one
// bus when the URLs are equal) and the CAN transport ('lcm': the CAN frames carried over LCM,
// otherwise a SocketCAN interface). Failures are reported on stderr as "<program>: ..." with
// the program's exit code (LCM: 2, CAN over LCM: 2, SocketCAN: 3).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "io/can_transport.hpp"
#include "io/lcm_bus.hpp"

namespace fsw::io {

inline constexpr int kExitLcmOpenFailed = 2;
inline constexpr int kExitCanOpenFailed = 3;

class LcmBusPair {
 public:
  // Opens in_url, then out_url unless it is the same URL. False after the error line.
  bool open(const char* program, const std::string& in_url, const std::string& out_url);
  LcmBus& in() { return in_; }
  LcmBus& out() { return *out_; }

 private:
  LcmBus in_;
  LcmBus out_separate_;
  LcmBus* out_ = &in_;
};

// How this program sits on the CAN-over-LCM bus.
struct LcmCanEndpoint {
  std::int32_t node_id;
  bool receive;                  // subscribe to the frames of the other node
  const char* start_error;       // printed when the channel cannot be subscribed (null: silent)
  const char* channel = "CAN0";  // this follower's CAN-over-LCM channel (io/channel_names.hpp); must outlive the transport
};

struct CanOpenResult {
  std::unique_ptr<CanTransport> transport;  // null on failure
  bool socketcan = false;
  int exit_code = 0;                        // the program's exit code on failure
};

// `can` is "lcm" (frames on `lcm_bus`, channel endpoint.channel) or a SocketCAN interface name.
CanOpenResult open_can(const char* program, const std::string& can, LcmBus* lcm_bus, const LcmCanEndpoint& endpoint);

}  // namespace fsw::io

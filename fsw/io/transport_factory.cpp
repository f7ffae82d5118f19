#include "io/transport_factory.hpp"

#include <cstdio>

#include "io/lcm_can_transport.hpp"
#include "io/socketcan_transport.hpp"

namespace fsw::io {
namespace {

bool open_bus(const char* program, LcmBus& bus, const std::string& url) {
  if (bus.open(url.c_str())) return true;
  std::fprintf(stderr, "%s: cannot open LCM '%s' (only ttl=0 udpm or memq are accepted)\n", program, url.c_str());
  return false;
}

CanOpenResult open_lcm_can(const char* program, LcmBus* bus, const LcmCanEndpoint& endpoint) {
  auto t = std::make_unique<LcmCanTransport>(bus, endpoint.channel, endpoint.node_id);
  if (!t->start(endpoint.receive)) {
    if (endpoint.start_error != nullptr) std::fprintf(stderr, "%s: %s\n", program, endpoint.start_error);
    return CanOpenResult{nullptr, false, kExitLcmOpenFailed};
  }
  return CanOpenResult{std::move(t), false, 0};
}

CanOpenResult open_socketcan(const char* program, const std::string& ifname) {
  auto t = std::make_unique<SocketCanTransport>();
  const OpenStatus s = t->open(ifname.c_str());
  if (s != OpenStatus::kOk) {
    std::fprintf(stderr, "%s: cannot open CAN '%s': %s (use --can lcm on kernels without CAN)\n", program,
                 ifname.c_str(), to_string(s));
    return CanOpenResult{nullptr, false, kExitCanOpenFailed};
  }
  return CanOpenResult{std::move(t), true, 0};
}

}  // namespace

bool LcmBusPair::open(const char* program, const std::string& in_url, const std::string& out_url) {
  if (!open_bus(program, in_, in_url)) return false;
  if (out_url == in_url) return true;
  if (!open_bus(program, out_separate_, out_url)) return false;
  out_ = &out_separate_;
  return true;
}

CanOpenResult open_can(const char* program, const std::string& can, LcmBus* lcm_bus, const LcmCanEndpoint& endpoint) {
  return can == "lcm" ? open_lcm_can(program, lcm_bus, endpoint) : open_socketcan(program, can);
}

}  // namespace fsw::io

// Fuzz target for the flight-side telecommand decoder and validator: arbitrary bytes become a
// wire sample (formation_ground_Telecommand, as delivered by DDS) and a flight state; decoding
// and validation must never crash, and anything accepted must satisfy the documented ranges.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "io/dds/telecommand.hpp"

namespace fd = fsw::io::dds;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  fd::FlightState st{};
  st.mode = static_cast<fd::Mode>(data[0] % 5);
  st.reconfig_available = (data[1] & 1) != 0;
  formation_ground_Telecommand w{};
  const std::size_t n = size - 2 < sizeof w ? size - 2 : sizeof w;
  std::memcpy(&w, data + 2, n);
  fd::Telecommand c{};
  if (fd::decode_telecommand(w, &c) != fd::RejectReason::kNone) return 0;
  const fd::Verdict v = fd::validate_telecommand(c, st);
  if (v.accepted != (v.reason == fd::RejectReason::kNone)) std::abort();
  if (!v.accepted) {
    if (fd::to_string(v.reason)[0] == '\0') std::abort();
    return 0;
  }
  const fd::CommandLimits lim{};
  switch (c.kind) {
    case fd::CommandKind::kSetRho0:
      if (!(c.args[0] >= lim.rho0_min_m && c.args[0] <= lim.rho0_max_m)) std::abort();
      if (st.mode == fd::Mode::kBoot || st.mode == fd::Mode::kReconfig) std::abort();
      break;
    case fd::CommandKind::kSetGains:
      if (!(c.args[0] > 0.0 && c.args[1] > 0.0 && c.args[0] <= 1.0 && c.args[1] <= 1.0)) std::abort();
      break;
    case fd::CommandKind::kSetMode: {
      const auto to = static_cast<fd::Mode>(static_cast<int>(c.args[0]));
      if (c.args[0] != std::floor(c.args[0]) || to == fd::Mode::kBoot) std::abort();
      if (to != st.mode && !fsw::interfaces::commanded_transition_allowed(st.mode, to, st.reconfig_available)) std::abort();
      break;
    }
    case fd::CommandKind::kStartReconfig:
      if (!st.reconfig_available || (st.mode != fd::Mode::kKeep && st.mode != fd::Mode::kStandby)) std::abort();
      break;
    case fd::CommandKind::kSetTarget:
      if (!std::isfinite(c.args[0]) || !std::isfinite(c.args[1]) || !std::isfinite(c.args[2])) std::abort();
      break;
    default:
      break;
  }
  return 0;
}

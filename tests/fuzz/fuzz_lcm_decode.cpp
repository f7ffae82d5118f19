// libFuzzer target: byte-level LCM decoding (lcm-gen C code: fingerprint, bounds) of every type
// the flight software accepts, then the validation of a decoded sensor packet. Raw bytes only: the
// structure-aware sensor target, which gets packets past decoding, is fuzz_sensor_stream.cpp.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "io/can_burst.hpp"
#include "io/message_validation.hpp"

extern "C" {
#include "formation_can_frame_t.h"
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const int n = static_cast<int>(size > 4096 ? 4096 : size);
  formation_sensor_t s{};
  if (formation_sensor_t_decode(data, 0, n, &s) >= 0) {
    const fsw::io::SensorCheck c = fsw::io::validate_sensor(s, fsw::io::SensorLimits{}, -1);
    if (c == fsw::io::SensorCheck::kOk) {
      // Accepted packets are finite and have a unit quaternion within tolerance.
      const double q = s.u[0] * s.u[0] + s.u[1] * s.u[1] + s.u[2] * s.u[2] + s.u[3] * s.u[3];
      if (!std::isfinite(q) || std::fabs(q - 1.0) > 1e-3 || !std::isfinite(s.t)) std::abort();
    }
    formation_sensor_t_decode_cleanup(&s);
  }
  formation_can_frame_t f{};
  if (formation_can_frame_t_decode(data, 0, n, &f) >= 0) {
    formation_can_frame_t_decode_cleanup(&f);
  }
  // A CAN-over-LCM burst: what the receive checks let through is a classic frame in range.
  formation_can_burst_t b{};
  if (formation_can_burst_t_decode(data, 0, n, &b) >= 0) {
    const std::size_t count = fsw::io::burst_count(b);
    if (count > fsw::io::kMaxBurstFrames) std::abort();
    for (std::size_t i = 0; i < count; ++i) {
      fsw::io::CanFrame fr{};
      if (fsw::io::unpack_burst_frame(b, i, &fr) && (fr.id > 0x7FFu || fr.dlc > 8 || fr.extended)) std::abort();
    }
    formation_can_burst_t_decode_cleanup(&b);
  }
  return 0;
}

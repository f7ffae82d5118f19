// libFuzzer target: byte-level LCM decoding (lcm-gen C code: fingerprint, bounds) of every type
// the flight software accepts, then the validation of a decoded sensor packet. Raw bytes only: the
// structure-aware sensor target, which gets packets past decoding, is fuzz_sensor_stream.cpp.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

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
  return 0;
}

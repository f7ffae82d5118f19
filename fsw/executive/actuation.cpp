#include "executive/actuation.hpp"

#include "executive/allocation.hpp"
#include "io/can_codec.hpp"

namespace fsw::executive {

void actuate(const ModeCommand& cmd, Mode mode, std::int64_t step, double max_thrust, CycleOutput* out,
             GncCounters* counters) {
  io::ThrusterCommand c{};
  if (cmd.actuation == Actuation::kAllocate) {
    const AllocationResult a = allocate(cmd.force_body, cmd.torque_body, max_thrust);
    if (a.status == AllocationStatus::kSaturated) {
      ++counters->saturations;
    }
    c.thrust_n = a.thrust;
  } else if (cmd.actuation == Actuation::kDirect) {
    c.thrust_n = cmd.thrust_n;
  }
  c.seq = static_cast<std::uint8_t>(step % interfaces::can::kSeqModulo);
  c.mode = mode;
  out->command = c;
  if (io::encode_thruster_command(c, &out->frames) != io::CodecStatus::kOk) {
    ++counters->encode_failures;
    c.thrust_n.fill(0.0);  // cannot fail: zero is always encodable
    (void)io::encode_thruster_command(c, &out->frames);
    out->command = c;
  }
  out->command_ready = true;
}

}  // namespace fsw::executive

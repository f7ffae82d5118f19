// libFuzzer target: a telecommand as the flight software receives it from DDS -- a serialized
// payload (4-byte encapsulation header + CDR body of formation_ground_Telecommand) checked and
// byte-swapped by Cyclone DDS's receive path (dds_stream_normalize_data), read into the sample
// (dds_stream_read), then decode_telecommand and validate_telecommand (fsw/io/dds/telecommand.cpp)
// against a flight state.
//
// Input: [0] flight mode, [1] bit 0 reconfiguration available, then the payload.
// The custom mutator reads the payload into the generated struct, changes its fields by name
// (kind, args near the CommandLimits bounds, NaN/Inf, ids, the origin string and its terminator),
// and writes it again with Cyclone's serializer in XCDR1 or XCDR2, little or big endian; a
// payload that does not read becomes a fresh valid command. Fields added to the IDL later are
// serialized by the same descriptor (left zero here), so the target keeps working.
//
// Oracle: an accepted sample re-serializes and reads back to the same fields; the validator's
// verdict is consistent and what it accepts is within the documented ranges.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "io/dds/telecommand.hpp"
#include "mutate.hpp"

extern "C" {
#include <dds/ddsi/ddsi_cdrstream.h>
}

namespace {

namespace fd = fsw::io::dds;
using Wire = formation_ground_Telecommand;

// RTPS encapsulation identifiers (big-endian on the wire; DDSI-RTPS 2.5 Table 10.3).
constexpr std::uint8_t kCdrBe = 0x00, kCdrLe = 0x01, kCdr2Be = 0x06, kCdr2Le = 0x07;
constexpr std::uint32_t kXcdr1 = 1, kXcdr2 = 2;
constexpr std::size_t kPrefix = 2 + 4;      // flight state + encapsulation header
constexpr std::size_t kMaxBody = 1024;

void fail(const char* why) {
  std::fprintf(stderr, "fuzz_telecommand_wire: %s\n", why);
  std::abort();
}

const std::uint32_t* ops() { return formation_ground_Telecommand_desc.m_ops; }

// The receive path: header -> byte order and XCDR version, normalize (bounds, lengths, string
// terminators, byte swap) in an aligned copy, then read. false: the payload is refused.
bool read_payload(const std::uint8_t* p, std::size_t n, Wire* w) {
  if (n < 4 || n - 4 > kMaxBody || p[0] != 0) return false;
  bool big = false;
  std::uint32_t xcdr = kXcdr1;
  switch (p[1]) {
    case kCdrBe: big = true; break;
    case kCdrLe: break;
    case kCdr2Be: big = true; xcdr = kXcdr2; break;
    case kCdr2Le: xcdr = kXcdr2; break;
    default: return false;
  }
  alignas(8) static char body[kMaxBody];
  const auto size = static_cast<std::uint32_t>(n - 4);
  std::memcpy(body, p + 4, size);
  std::uint32_t off = 0;
  if (dds_stream_normalize_data(body, &off, size, big, xcdr, ops()) == nullptr) return false;
  dds_istream_t is{};
  dds_istream_init(&is, size, body, xcdr);
  *w = Wire{};
  (void)dds_stream_read(&is, reinterpret_cast<char*>(w), ops());
  dds_istream_fini(&is);
  return true;
}

// Serializes w after a 4-byte header; returns the payload size, 0 if it does not fit.
std::size_t write_payload(const Wire& w, bool big, std::uint32_t xcdr, std::uint8_t* out, std::size_t max) {
  const std::uint8_t id = xcdr == kXcdr2 ? (big ? kCdr2Be : kCdr2Le) : (big ? kCdrBe : kCdrLe);
  std::size_t n = 0;
  const char* src = reinterpret_cast<const char*>(&w);
  if (big) {
    dds_ostreamBE_t os{};
    dds_ostreamBE_init(&os, 0, xcdr);
    (void)dds_stream_writeBE(&os, src, ops());
    n = os.x.m_index;
    if (4 + n <= max) std::memcpy(out + 4, os.x.m_buffer, n);
    dds_ostreamBE_fini(&os);
  } else {
    dds_ostreamLE_t os{};
    dds_ostreamLE_init(&os, 0, xcdr);
    (void)dds_stream_writeLE(&os, src, ops());
    n = os.x.m_index;
    if (4 + n <= max) std::memcpy(out + 4, os.x.m_buffer, n);
    dds_ostreamLE_fini(&os);
  }
  if (4 + n > max) return 0;
  out[0] = 0;
  out[1] = id;
  out[2] = 0;
  out[3] = 0;
  return 4 + n;
}

// A value for args[i] on or next to a bound of kind's check (CommandLimits), or hostile.
double arg_value(fuzz::Rng& r) {
  const fd::CommandLimits l{};
  const double bounds[] = {l.rho0_min_m, l.rho0_max_m, l.gain_min, l.gain_max, l.target_max_m,
                           l.reconfig_size_min_m, l.reconfig_size_max_m, l.reconfig_duration_min_s,
                           l.reconfig_duration_max_s, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 2.5};
  if (r.chance(4)) return fuzz::hostile_double(r);
  const double b = bounds[r.below(sizeof bounds / sizeof bounds[0])];
  return r.chance(2) ? b : fuzz::near_bound(r, b);
}

void mutate_fields(fuzz::Rng& r, Wire* w) {
  switch (r.below(6)) {
    case 0: w->kind = static_cast<std::uint8_t>(r.chance(4) ? r.next() : r.below(static_cast<std::size_t>(fd::CommandKind::kCount) + 1)); break;
    case 1:
    case 2: w->args[r.below(sizeof w->args / sizeof w->args[0])] = arg_value(r); break;
    case 3: w->cmd_id = r.chance(2) ? r.next() : static_cast<std::uint64_t>(fuzz::hostile_int64(r)); break;
    case 4: w->spacecraft_id = static_cast<std::uint32_t>(r.chance(2) ? r.below(3) : r.next()); break;
    default: {  // origin: a length from 0 to full, printable or not
      const std::size_t len = r.below(sizeof w->origin);
      for (std::size_t i = 0; i < len; ++i) w->origin[i] = static_cast<char>(r.chance(8) ? r.next() : 'a' + r.below(26));
      w->origin[len] = '\0';
      break;
    }
  }
}

}  // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
  fuzz::Rng r(seed);
  if (max_size < kPrefix + 64) return LLVMFuzzerMutate(data, size, max_size);
  Wire w{};
  const bool ok = size >= kPrefix && read_payload(data + 2, size - 2, &w);
  if (!ok || r.chance(64)) {
    w = Wire{};
    w.kind = static_cast<std::uint8_t>(r.below(static_cast<std::size_t>(fd::CommandKind::kCount)));
    w.cmd_id = 1 + r.below(1000);
    for (double& a : w.args) a = arg_value(r);
    std::snprintf(w.origin, sizeof w.origin, "console");
  }
  if (size < 2) data[0] = data[1] = 0;
  if (r.chance(8)) {  // the flight state
    data[0] = static_cast<std::uint8_t>(r.below(6));
    data[1] = static_cast<std::uint8_t>(r.below(2));
  }
  if (ok && r.chance(6)) {  // byte-level damage of the payload: lengths, terminators, truncation
    return 2 + LLVMFuzzerMutate(data + 2, size - 2, max_size - 2);
  }
  for (std::size_t k = 1 + r.below(3); k > 0; --k) mutate_fields(r, &w);
  const std::size_t n = write_payload(w, r.chance(3), r.chance(2) ? kXcdr2 : kXcdr1, data + 2, max_size - 2);
  return n == 0 ? size : 2 + n;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < kPrefix) return 0;
  fd::FlightState st{};
  st.mode = static_cast<fd::Mode>(data[0] % fsw::interfaces::kModeCount);
  st.reconfig_available = (data[1] & 1) != 0;
  Wire w{};
  if (!read_payload(data + 2, size - 2, &w)) return 0;
  // Round trip: what was read serializes again and reads back to the same fields.
  std::uint8_t again[4 + kMaxBody];
  const std::size_t n = write_payload(w, false, kXcdr1, again, sizeof again);
  Wire w2{};
  if (n == 0 || !read_payload(again, n, &w2)) fail("a read sample does not serialize again");
  if (w2.kind != w.kind || w2.cmd_id != w.cmd_id || std::memcmp(w2.args, w.args, sizeof w.args) != 0 ||
      std::strncmp(w2.origin, w.origin, sizeof w.origin) != 0) {
    fail("round trip changed the sample");
  }
  fd::Telecommand c{};
  if (fd::decode_telecommand(w, &c) != fd::RejectReason::kNone) return 0;
  const fd::Verdict v = fd::validate_telecommand(c, st);
  if (v.accepted != (v.reason == fd::RejectReason::kNone)) fail("verdict inconsistent");
  if (!v.accepted) return 0;
  const fd::CommandLimits lim{};
  switch (c.kind) {
    case fd::CommandKind::kSetRho0:
      if (!(c.args[0] >= lim.rho0_min_m && c.args[0] <= lim.rho0_max_m)) fail("rho0 out of range");
      break;
    case fd::CommandKind::kSetGains:
      if (!(c.args[0] >= lim.gain_min && c.args[0] <= lim.gain_max && c.args[1] >= lim.gain_min &&
            c.args[1] <= lim.gain_max)) {
        fail("gains out of range");
      }
      break;
    case fd::CommandKind::kSetMode:
      if (c.args[0] != std::floor(c.args[0]) || static_cast<fd::Mode>(static_cast<int>(c.args[0])) == fd::Mode::kBoot) {
        fail("mode not a commandable mode code");
      }
      break;
    case fd::CommandKind::kStartReconfig:
      if (!st.reconfig_available) fail("reconfiguration accepted without a plan");
      if (!(c.args[0] >= lim.reconfig_size_min_m && c.args[0] <= lim.reconfig_size_max_m)) fail("size out of range");
      break;
    case fd::CommandKind::kSetTarget:
      if (!(std::hypot(c.args[0], c.args[1], c.args[2]) <= lim.target_max_m)) fail("target out of range");
      break;
    default:
      break;
  }
  return 0;
}

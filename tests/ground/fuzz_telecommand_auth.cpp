// Fuzz target for the telecommand path the flight software runs on every sample: decode ->
// authenticate (HMAC-SHA-256, key id, sequence number) -> validate. Structure-aware: the input
// is read as fields, not as raw memory, in two shapes chosen by its first byte:
//   raw     every field, the MAC included, from the input: whatever the authenticator accepts
//           must carry the MAC that OpenSSL's own HMAC() computes over the canonical encoding
//           (an independent implementation), under a loaded, active key, with a fresh sequence
//           number;
//   signed  a correctly signed command from the input's fields, then one bit flipped at a
//           position the input chooses (or none): unmodified it must authenticate; any flip in
//           an authenticated field or in the MAC must be refused, a flip in the origin label
//           (not authenticated) must not matter.
#include <openssl/hmac.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "io/dds/telecommand.hpp"
#include "security/command_auth.hpp"

namespace fd = fsw::io::dds;
namespace fs = fsw::security;

namespace {

struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  template <typename T>
  T get() {
    T v{};
    const std::size_t k = n < sizeof v ? n : sizeof v;
    std::memcpy(&v, p, k);
    p += k;
    n -= k;
    return v;
  }
};

constexpr std::uint32_t kKeyIds[2] = {11, 22};  // 22 is retired
constexpr std::uint64_t kLastSeq = 1000;          // last accepted under key 11

fs::KeyEntry key(std::uint32_t id) {
  fs::KeyEntry k{};
  k.key_id = id;
  for (std::size_t i = 0; i < k.key.size(); ++i) k.key[i] = static_cast<std::uint8_t>(id * 7 + i);
  return k;
}

fs::CommandAuthenticator& authenticator() {
  static fs::CommandAuthenticator* a = [] {
    auto* x = new fs::CommandAuthenticator();
    char path[] = "/tmp/fsw-fuzz-auth-XXXXXX";
    const int fd = mkstemp(path);
    if (fd >= 0) ::close(fd);
    std::remove(path);
    char err[fs::kErrorMax];
    if (!x->add_key(key(kKeyIds[0])) || !x->add_key(key(kKeyIds[1])) || !x->add_key(key(33)) ||
        !x->open_state(path, true, err, sizeof err)) {
      std::abort();
    }
    fsw::interfaces::Telecommand c{};
    c.key_id = kKeyIds[0];
    c.auth_seq = kLastSeq;
    fs::HmacSha256 h;
    const fs::KeyEntry k = key(kKeyIds[0]);
    h.set_key(k.key.data(), k.key.size());
    fs::Mac m{};
    fs::sign(h, c, &m);
    if (x->accept(c, m.data()) != fd::RejectReason::kNone || x->retire(kKeyIds[1]) != fd::RejectReason::kNone) {
      std::abort();
    }
    return x;
  }();
  return *a;
}

void fill(Reader* r, formation_ground_Telecommand* w) {
  w->spacecraft_id = r->get<std::uint32_t>();
  w->cmd_id = r->get<std::uint64_t>();
  w->kind = r->get<std::uint8_t>();
  for (double& a : w->args) a = r->get<double>();
  for (char& ch : w->origin) ch = static_cast<char>(r->get<std::uint8_t>());
  w->key_id = r->get<std::uint32_t>();
  w->seq = r->get<std::uint64_t>();
}

void check_raw(const formation_ground_Telecommand& w, const fd::Telecommand& c, fd::RejectReason r) {
  if (r != fd::RejectReason::kNone) return;
  fs::Canonical enc{};
  fs::canonical_encoding(c, &enc);
  const fs::KeyEntry k = key(c.key_id);
  std::uint8_t ref[32];
  unsigned len = 0;
  HMAC(EVP_sha256(), k.key.data(), static_cast<int>(k.key.size()), enc.data(), enc.size(), ref, &len);
  if (len != 32 || std::memcmp(ref, w.mac, 32) != 0) std::abort();  // accepted without the right MAC
  if (c.key_id != kKeyIds[0] && c.key_id != 33) std::abort();       // unknown or retired key
  if (c.key_id == kKeyIds[0] && c.auth_seq <= kLastSeq) std::abort();  // replay accepted
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  Reader r{data, size};
  const auto shape = r.get<std::uint8_t>();
  const auto flip = r.get<std::uint16_t>();  // bit to flip in the signed shape (>= total bits: none)
  fd::FlightState st{};
  const auto sb = r.get<std::uint8_t>();
  st.mode = static_cast<fd::Mode>(sb % 5);
  st.reconfig_available = (sb & 8) != 0;
  formation_ground_Telecommand w{};
  fill(&r, &w);
  fs::CommandAuthenticator& auth = authenticator();
  const bool signed_shape = (shape & 1) != 0;
  if (signed_shape) {
    w.origin[sizeof w.origin - 1] = '\0';
    w.kind = static_cast<std::uint8_t>(w.kind % static_cast<std::uint8_t>(fd::CommandKind::kCount));
    w.key_id = (shape & 2) != 0 ? 33 : kKeyIds[0];
    w.seq = kLastSeq + 1 + (w.seq % 1000000);
    fd::Telecommand c{};
    if (fd::decode_telecommand(w, &c) != fd::RejectReason::kNone) std::abort();
    fs::HmacSha256 h;
    const fs::KeyEntry k = key(w.key_id);
    h.set_key(k.key.data(), k.key.size());
    fs::Mac m{};
    fs::sign(h, c, &m);
    std::memcpy(w.mac, m.data(), 32);
    if (auth.check(c, w.mac) != fd::RejectReason::kNone) std::abort();  // a genuine command refused
    // The authenticated fields are spacecraft_id, cmd_id, kind, args, key_id, seq; then mac.
    constexpr std::size_t kBits = 8 * (4 + 8 + 1 + 48 + 4 + 8 + 32 + sizeof w.origin);
    const std::size_t bit = flip % (kBits + 64);  // some inputs flip nothing
    if (bit >= kBits) return 0;
    std::uint8_t* fields[] = {reinterpret_cast<std::uint8_t*>(&w.spacecraft_id), reinterpret_cast<std::uint8_t*>(&w.cmd_id),
                              &w.kind, reinterpret_cast<std::uint8_t*>(w.args), reinterpret_cast<std::uint8_t*>(&w.key_id),
                              reinterpret_cast<std::uint8_t*>(&w.seq), w.mac, reinterpret_cast<std::uint8_t*>(w.origin)};
    const std::size_t sizes[] = {4, 8, 1, 48, 4, 8, 32, sizeof w.origin};
    std::size_t byte = bit / 8, f = 0;
    while (byte >= sizes[f]) byte -= sizes[f++];
    fields[f][byte] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    fd::Telecommand c2{};
    const fd::RejectReason dr = fd::decode_telecommand(w, &c2);
    const bool origin = f == 7;
    if (dr != fd::RejectReason::kNone) {
      if (!(origin || f == 2)) std::abort();  // only an unterminated origin or a bad kind fails decoding
      return 0;
    }
    const fd::RejectReason ar = auth.check(c2, w.mac);
    if (origin != (ar == fd::RejectReason::kNone)) std::abort();  // a flipped bit authenticated (or origin mattered)
    return 0;
  }
  fd::Telecommand c{};
  if (fd::decode_telecommand(w, &c) != fd::RejectReason::kNone) return 0;
  for (std::uint8_t& b : w.mac) b = r.get<std::uint8_t>();
  const fd::RejectReason ar = auth.check(c, w.mac);
  check_raw(w, c, ar);
  if (ar == fd::RejectReason::kNone) {
    const fd::Verdict v = fd::validate_telecommand(c, st);
    if (v.accepted != (v.reason == fd::RejectReason::kNone)) std::abort();
  }
  return 0;
}

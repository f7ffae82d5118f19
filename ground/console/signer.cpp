#include "console/signer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>

#include "security/command_auth.hpp"

namespace ground {

namespace fs = fsw::security;

bool CommandSigner::open(const std::string& key_file, std::uint32_t key_id, const std::string& seq_file,
                         std::string* error) {
  std::array<fs::KeyEntry, fs::kMaxKeys> keys{};
  char err[fs::kErrorMax] = "";
  const int n = fs::read_key_file(key_file.c_str(), &keys, err, sizeof err);
  if (n < 0) {
    *error = err;
    return false;
  }
  const fs::KeyEntry* k = nullptr;
  for (int i = 0; i < n; ++i) {
    if (key_id == 0 || keys[static_cast<std::size_t>(i)].key_id == key_id) {
      k = &keys[static_cast<std::size_t>(i)];
      break;
    }
  }
  if (k == nullptr) {
    *error = "key id " + std::to_string(key_id) + " not in " + key_file;
    return false;
  }
  key_id_ = k->key_id;
  key_.set_key(k->key.data(), k->key.size());
  keys.fill(fs::KeyEntry{});
  seq_file_ = seq_file.empty() ? key_file + ".seq" : seq_file;
  std::ifstream in(seq_file_);
  unsigned long long stored_id = 0, stored = 0;
  if (in >> stored_id >> stored && stored_id == key_id_) seq_ = stored;
  return true;
}

bool CommandSigner::save(std::uint64_t seq, std::string* error) const {
  const std::string tmp = seq_file_ + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) {
    *error = "cannot write the command counter " + tmp;
    return false;
  }
  char line[64];
  const int len = std::snprintf(line, sizeof line, "%u %llu\n", key_id_, static_cast<unsigned long long>(seq));
  const bool ok = ::write(fd, line, static_cast<std::size_t>(len)) == len && ::fsync(fd) == 0;
  if (::close(fd) != 0 || !ok || std::rename(tmp.c_str(), seq_file_.c_str()) != 0) {
    *error = "cannot save the command counter " + seq_file_;
    (void)::unlink(tmp.c_str());
    return false;
  }
  return true;
}

bool CommandSigner::sign(fsw::interfaces::Telecommand* c, formation_ground_Telecommand* wire, std::string* error) {
  const auto now_us = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
  const std::uint64_t next = seq_ + 1 > now_us ? seq_ + 1 : now_us;
  if (!save(next, error)) return false;
  seq_ = next;
  c->key_id = key_id_;
  c->auth_seq = next;
  fs::Mac mac{};
  fs::sign(key_, *c, &mac);
  wire->key_id = c->key_id;
  wire->seq = c->auth_seq;
  for (std::size_t i = 0; i < mac.size(); ++i) wire->mac[i] = mac[i];
  return true;
}

}  // namespace ground

#include "io/dds/link_security.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace fsw::io::dds {

namespace {

bool has_security_section(const std::string& xml) {
  return xml.find("<Security") != std::string::npos || xml.find("<DDSSecurity") != std::string::npos;
}

}  // namespace

bool transport_has_dds_security(const char* cyclonedds_uri) {
  if (cyclonedds_uri == nullptr) {
    return false;
  }
  std::stringstream list(cyclonedds_uri);
  std::string item;
  while (std::getline(list, item, ',')) {
    const std::size_t start = item.find_first_not_of(" \t");
    if (start == std::string::npos) continue;
    item.erase(0, start);
    if (item[0] == '<') {
      if (has_security_section(item)) return true;
      continue;
    }
    std::string path = item;
    for (const char* prefix : {"file://", "file:"}) {
      if (path.rfind(prefix, 0) == 0) {
        path.erase(0, std::string(prefix).size());
        break;
      }
    }
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    if (has_security_section(text.str())) return true;
  }
  return false;
}

bool setup_link_security(const LinkSecurityOptions& o, security::CommandAuthenticator* auth, BridgeConfig* config,
                         std::string* error, std::string* warning) {
  char err[security::kErrorMax] = "";
  config->transport_secured = transport_has_dds_security(std::getenv("CYCLONEDDS_URI"));
  if (o.insecure) {
    if (!o.command_keys.empty()) {
      *error = "--insecure and --command-keys exclude each other";
      return false;
    }
    config->auth = nullptr;
    return true;
  }
  if (o.command_keys.empty() || o.auth_state.empty()) {
    *error = "the ground link authenticates telecommands: give --command-keys and --auth-state "
             "(ground/security/make-credentials makes the keys), or --insecure";
    return false;
  }
  if (!auth->load_keys(o.command_keys.c_str(), err, sizeof err)) {
    *error = err;
    return false;
  }
  if (!auth->open_state(o.auth_state.c_str(), o.auth_state_init, err, sizeof err)) {
    *warning = err;  // runs, refusing every command
  }
  config->auth = auth;
  return true;
}

void announce_link_security(const LinkSecurityOptions& o, DdsBridge* bridge, const std::string& warning) {
  if (!bridge->transport_secured()) {
    const char* text = "ground link transport without DDS Security (CYCLONEDDS_URI has no <Security>)";
    std::fprintf(stderr, "fsw: WARNING: %s\n", text);
    (void)bridge->push_event(Severity::kWarning, 0.0, text);
  }
  if (o.insecure) {
    const char* text = "INSECURE ground link: telecommands are NOT authenticated (--insecure)";
    std::fprintf(stderr, "fsw: WARNING: %s\n", text);
    (void)bridge->push_event(Severity::kCritical, 0.0, text);
  }
  if (!warning.empty()) {
    std::fprintf(stderr, "fsw: CRITICAL: %s\n", warning.c_str());
    (void)bridge->push_event(Severity::kCritical, 0.0, "anti-replay state unavailable: every telecommand refused");
  }
}

}  // namespace fsw::io::dds

#include "io/dds/link_security.hpp"

#include <cstdio>

namespace fsw::io::dds {

bool setup_link_security(const LinkSecurityOptions& o, security::CommandAuthenticator* auth, BridgeConfig* config,
                         std::string* error, std::string* warning) {
  char err[security::kErrorMax] = "";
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

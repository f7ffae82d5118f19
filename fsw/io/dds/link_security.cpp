#include "io/dds/link_security.hpp"

#include <cstdio>
#include <cstdlib>

#include "io/dds/transport_security.hpp"

namespace fsw::io::dds {

bool transport_allowed(bool insecure_transport, bool* secured, std::string* crl_path, std::string* error) {
  TransportSecurity ts{};
  std::string why;
  *secured = check_transport_security(std::getenv("CYCLONEDDS_URI"), &ts, &why);
  *crl_path = *secured ? ts.crl_path : std::string();
  if (*secured || insecure_transport) return true;
  *error = "secure ground link refused: " + why +
           " (give the participant's make-credentials cyclonedds.xml after the base configuration in "
           "CYCLONEDDS_URI; --insecure-transport or --insecure opt out explicitly)";
  return false;
}

bool setup_link_security(const LinkSecurityOptions& o, security::CommandAuthenticator* auth, BridgeConfig* config,
                         std::string* error, std::string* warning) {
  char err[security::kErrorMax] = "";
  std::string crl;
  if (!transport_allowed(o.insecure || o.insecure_transport, &config->transport_secured, &crl, error)) {
    return false;
  }
  config->crl_path = crl;  // the bridge thread watches it (revocation on a running link)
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
  } else if (auth->active_keys() == 0) {
    // Every key of the file was retired (by telecommand, persisted): a lock-out, as loud as a
    // lost state. Only a new key (make-credentials, restart) commands again.
    *warning = "every command key in " + o.command_keys + " is retired: add a new one (docs/ground.md \"Rotation\")";
  }
  config->auth = auth;
  return true;
}

void announce_link_security(const LinkSecurityOptions& o, DdsBridge* bridge, const std::string& warning) {
  if (!bridge->transport_secured()) {
    const char* text = "ground link transport without DDS Security (--insecure-transport/--insecure)";
    std::fprintf(stderr, "fsw: WARNING: %s\n", text);
    (void)bridge->push_event(Severity::kWarning, 0.0, text);
  }
  if (o.insecure) {
    const char* text = "INSECURE ground link: telecommands are NOT authenticated (--insecure)";
    std::fprintf(stderr, "fsw: WARNING: %s\n", text);
    (void)bridge->push_event(Severity::kCritical, 0.0, text);
  }
  if (!warning.empty()) {
    const std::string text = "every telecommand refused: " + warning;  // the fact first (events are 119 chars)
    std::fprintf(stderr, "fsw: CRITICAL: %s\n", text.c_str());
    (void)bridge->push_event(Severity::kCritical, 0.0, text.c_str());
  }
}

}  // namespace fsw::io::dds

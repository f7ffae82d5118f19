// The ground link's security settings at start-up (fsw --ground): telecommand authentication
// (key file, anti-replay state) or an explicit --insecure, which is announced loudly (stderr,
// a CRITICAL event, and bit 0 of link_insecure in every telemetry sample); and DDS Security on
// the transport (transport_security.hpp). Secure mode fails closed: without a complete, usable
// <Security> section in CYCLONEDDS_URI the link refuses to start, before any thread or DDS
// participant exists. Only an explicit --insecure or --insecure-transport runs without it,
// with a WARNING on stderr and as an event, and bit 1 of link_insecure. Initialisation only.
#pragma once

#include <string>

#include "io/dds/dds_bridge.hpp"
#include "security/command_auth.hpp"

namespace fsw::io::dds {

struct LinkSecurityOptions {
  std::string command_keys;  // key file (make-credentials), mode 0600
  std::string auth_state;    // anti-replay state file (persisted per-key sequence numbers)
  bool auth_state_init = false;  // create the state if missing (first run with fresh keys only)
  bool insecure = false;     // accept unauthenticated telecommands (debugging); implies the next
  bool insecure_transport = false;  // run without DDS Security (telecommands still authenticated)
};

// Loads keys and state into *auth and points config->auth at it, or (insecure) leaves it null.
// Returns false with a message: neither keys nor --insecure given, unreadable/unsafe key file,
// or (secure transport) CYCLONEDDS_URI without a usable DDS Security configuration.
// A missing or corrupt state is not a start-up failure: the fsw runs and refuses every command
// (kAuthStateUnavailable) until re-keyed; *warning says so. So it does when every key of the
// file is retired (each command refused kKeyRetired).
bool setup_link_security(const LinkSecurityOptions& o, security::CommandAuthenticator* auth, BridgeConfig* config,
                         std::string* error, std::string* warning);

// The transport check alone (also the console's): true if the link may start. Secure (neither
// opt-out): CYCLONEDDS_URI must secure the link, else false with *error saying what is missing.
// *secured: whether it does; *crl_path: its CRL file (empty if none).
bool transport_allowed(bool insecure_transport, bool* secured, std::string* crl_path, std::string* error);

// After start(): the CRITICAL event of an insecure link (and its line on stderr).
void announce_link_security(const LinkSecurityOptions& o, DdsBridge* bridge, const std::string& warning);

}  // namespace fsw::io::dds

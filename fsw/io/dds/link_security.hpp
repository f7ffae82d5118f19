// The ground link's security settings at start-up (fsw --ground): telecommand authentication
// (key file, anti-replay state) or an explicit --insecure, which is announced loudly (stderr,
// a CRITICAL event, and bit 0 of link_insecure in every telemetry sample); and whether the
// Cyclone configuration (CYCLONEDDS_URI) has a DDS Security section: if not, a WARNING on
// stderr and as an event, and bit 1 of link_insecure. Initialisation only.
#pragma once

#include <string>

#include "io/dds/dds_bridge.hpp"
#include "security/command_auth.hpp"

namespace fsw::io::dds {

struct LinkSecurityOptions {
  std::string command_keys;  // key file (make-credentials), mode 0600
  std::string auth_state;    // anti-replay state file (persisted per-key sequence numbers)
  bool auth_state_init = false;  // create the state if missing (first run with fresh keys only)
  bool insecure = false;     // accept unauthenticated telecommands (debugging)
};

// Loads keys and state into *auth and points config->auth at it, or (insecure) leaves it null.
// Returns false with a message: neither keys nor --insecure given, unreadable/unsafe key file.
// A missing or corrupt state is not a start-up failure: the fsw runs and refuses every command
// (kAuthStateUnavailable) until re-keyed; *warning says so.
bool setup_link_security(const LinkSecurityOptions& o, security::CommandAuthenticator* auth, BridgeConfig* config,
                         std::string* error, std::string* warning);

// True if the Cyclone configuration string (CYCLONEDDS_URI: comma-separated file URIs and/or
// XML fragments) has a <Security> (or <DDSSecurity>) section. Reads the files it names.
bool transport_has_dds_security(const char* cyclonedds_uri);

// After start(): the CRITICAL event of an insecure link (and its line on stderr).
void announce_link_security(const LinkSecurityOptions& o, DdsBridge* bridge, const std::string& warning);

}  // namespace fsw::io::dds

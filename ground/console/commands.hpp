// The console's command line: parsing with argument checking, and the verification record of
// every telecommand sent (stages received -> accepted/rejected -> executed/failed, or timed out).
//
//   noop
//   mode <standby|keep|safe|reconfig>
//   rho0 <metres>
//   gains <alpha> <beta>
//   target <x> <y> <z>           (ECI, m)
//   reconfig <size_m> <duration_s>
//   ack <point|all>              (console only: acknowledge a latched limit)
// A leading '!' sends the command without the console's range check (the flight software still
// validates it); this exists to exercise the flight-side rejection.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "io/dds/telecommand.hpp"
#include "link/ground_link.hpp"

namespace ground {

namespace fd = fsw::io::dds;

struct ParsedLine {
  enum class Type { kTelecommand, kAckLimit, kHelp, kQuit } type = Type::kTelecommand;
  fd::Telecommand cmd{};   // kTelecommand
  std::string argument;    // kAckLimit: the point or "all"
  bool checked = true;     // range-checked on the ground
};

// Returns false with a message for unknown commands, wrong argument counts, numbers that do not
// parse, and (unless the line starts with '!') values outside fd::CommandLimits.
bool parse_command_line(const std::string& line, ParsedLine* out, std::string* error);
std::string command_help();
formation_ground_Telecommand to_wire(const fd::Telecommand& c, const std::string& origin);

struct CommandRecord {
  std::uint64_t cmd_id = 0;
  std::string text;
  std::int64_t sent_ns = 0;
  std::vector<fd::Stage> stages;
  std::string reason;         // of a rejection or failure
  bool final = false;         // rejected, executed, failed or timed out
  fd::Stage last = fd::Stage::kReceived;
  bool any = false;           // at least one stage seen
};

class VerificationTracker {
 public:
  void sent(std::uint64_t cmd_id, const std::string& text, std::int64_t now_ns);
  // Applies one acknowledgement; returns true if it changed a known record. Acks for commands
  // this console did not send (history from other consoles) are kept too.
  bool on_ack(const CommandAck& ack, std::int64_t now_ns);
  // Marks commands without a final stage after timeout_ns as TIMED_OUT; returns their ids.
  std::vector<std::uint64_t> check_timeouts(std::int64_t now_ns, std::int64_t timeout_ns);
  const std::map<std::uint64_t, CommandRecord>& records() const { return records_; }
  static std::string stages_text(const CommandRecord& r);

 private:
  std::map<std::uint64_t, CommandRecord> records_;
};

}  // namespace ground

// The console's command line: parsing with argument checking, and the verification record of
// every telecommand sent (stages received -> accepted/rejected -> executed/failed, or timed out).
//
//   noop
//   mode <standby|keep|safe|reconfig>
//   rho0 <metres>
//   gains <alpha> <beta>
//   target <x> <y> <z>           (ECI, m)
//   reconfig <size_m> <duration_s>
//   retire <key id>              (retires a command key; signed with another one)
//   ack <point|all>              (console only: acknowledge a latched limit)
// A leading '!' sends the command without the console's range check (the flight software still
// validates it); this exists to exercise the flight-side rejection.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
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

// One addressed spacecraft's verification of a command: its stages in the order they came.
struct CommandLeg {
  std::uint32_t spacecraft_id = 0;
  std::vector<fd::Stage> stages;
  std::string reason;         // of a rejection or failure
  bool final = false;         // rejected, executed, failed or timed out
  fd::Stage last = fd::Stage::kReceived;
  bool any = false;           // at least one stage seen
};

struct CommandRecord {
  std::uint64_t cmd_id = 0;
  std::string text;
  std::int64_t sent_ns = 0;
  int kind = -1;              // the CommandKind sent (-1: not known, not checked)
  std::uint32_t target = 0;   // the spacecraft id sent to, or fsw::interfaces::kBroadcastSpacecraftId
  // One leg per addressed follower (a broadcast: every follower not LOST when it was sent), at
  // most kMaxFollowers. Each follows the stage rules on its own.
  std::vector<CommandLeg> legs;
  // Over the legs: stages = the stages every leg has (in order), final = every leg final, last =
  // the one leg's last stage, or with several legs the first bad final stage (REJECTED, FAILED,
  // TIMED_OUT) of any, else the last common stage; reason = the one leg's, or "sc K: reason; ..".
  std::vector<fd::Stage> stages;
  std::string reason;
  bool final = false;
  fd::Stage last = fd::Stage::kReceived;
  bool any = false;
  const CommandLeg* leg(std::uint32_t spacecraft_id) const;
};

// Why an acknowledgement was not applied. Until telecommands are authenticated, anyone on the
// domain can write an ack: only acks that continue a command this console sent and is still
// waiting for from that spacecraft, in the order the flight software sends its stages, change a
// record.
enum class AckRejection : std::uint8_t {
  kNone = 0,
  kUnknownCommand,  // not sent by this console (or long since completed and forgotten)
  kAfterFinal,      // that spacecraft's leg already has a final stage (rejected/executed/failed/timed out)
  kDuplicateStage,  // the stage it already has (e.g. RECEIVED twice)
  kOutOfOrder,      // e.g. EXECUTED before ACCEPTED, ACCEPTED before RECEIVED
  kBadStage,        // not a stage the flight sends (TIMED_OUT is the ground's, or no such code)
  kKindMismatch,    // the command kind differs from the one sent under that id
  kNotAddressed,    // from a spacecraft the command was not sent to (or LOST when a broadcast went)
  kCount
};
const char* to_string(AckRejection r);

// Per follower (only followers commands were sent to): legs addressed to it and how they ended.
struct FollowerCommandStats {
  std::uint64_t sent = 0, acked = 0, executed = 0, rejected = 0, failed = 0, timed_out = 0;
  std::uint64_t acks_rejected = 0;  // acks from it that were not applied
};

struct TimedOut {
  std::uint64_t cmd_id = 0;
  std::uint32_t spacecraft_id = 0;
  int kind = -1;  // the CommandKind sent (-1: not known)
};

class VerificationTracker {
 public:
  // Completed commands kept (for the dashboard and the summary) besides the outstanding ones.
  static constexpr std::size_t kKeepCompleted = 256;
  // Outstanding commands at most: beyond, the oldest is declared TIMED_OUT at once.
  static constexpr std::size_t kMaxOutstanding = 1024;

  // A command sent to `target`, verified by the spacecraft in `addressed` (one for a single
  // follower; every live one for a broadcast; at most kMaxFollowers are kept).
  void sent(std::uint64_t cmd_id, const std::string& text, std::int64_t now_ns, int kind, std::uint32_t target,
            const std::vector<std::uint32_t>& addressed);
  // Applies one acknowledgement to the leg of its spacecraft; returns true if it changed a
  // record. Returns false for acks that are not the next stage of an outstanding leg of a
  // command of this console, with the reason in *why (counted in rejected()).
  bool on_ack(const CommandAck& ack, std::int64_t now_ns, AckRejection* why = nullptr);
  // Marks legs without a final stage after timeout_ns as TIMED_OUT; returns them.
  std::vector<TimedOut> check_timeouts(std::int64_t now_ns, std::int64_t timeout_ns);
  // The outstanding commands and the last kKeepCompleted completed ones, by id.
  const std::map<std::uint64_t, CommandRecord>& records() const { return records_; }
  std::size_t outstanding() const { return records_.size() - completed_.size(); }
  std::uint64_t completed_dropped() const { return completed_dropped_; }
  std::uint64_t rejected(AckRejection r) const { return rejected_[static_cast<std::size_t>(r)]; }
  std::uint64_t rejected_total() const;
  // Null for a follower no command was sent to.
  const FollowerCommandStats* stats_of(std::uint32_t spacecraft_id) const;
  static std::string stages_text(const CommandRecord& r);

 private:
  void completed(std::uint64_t cmd_id);
  FollowerCommandStats* stats(std::uint32_t spacecraft_id);
  void apply(CommandRecord* r, CommandLeg* leg, fd::Stage stage, const std::string& reason);

  std::map<std::uint64_t, CommandRecord> records_;
  std::deque<std::uint64_t> completed_;  // ids of final records, oldest first
  std::uint64_t completed_dropped_ = 0;
  std::array<std::uint64_t, static_cast<std::size_t>(AckRejection::kCount)> rejected_{};
  std::vector<std::pair<std::uint32_t, FollowerCommandStats>> per_follower_;  // at most kMaxFollowers
};

}  // namespace ground

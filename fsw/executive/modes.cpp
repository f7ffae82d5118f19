#include "executive/modes.hpp"

namespace fsw::executive {

const char* to_string(ModeReason r) {
  switch (r) {
    case ModeReason::kInit: return "init";
    case ModeReason::kCommand: return "command";
    case ModeReason::kStaleSensor: return "stale sensor data";
    case ModeReason::kGncFailure: return "repeated control-law failures";
    case ModeReason::kRefused: return "refused";
    case ModeReason::kComplete: return "manoeuvre complete";
  }
  return "?";
}

bool ModeManager::allowed(Mode from, Mode to) { return interfaces::transition_in_table(from, to); }

bool ModeManager::request(Mode to, ModeReason why, std::uint64_t cycle) {
  if (to == mode_) {
    return true;
  }
  if (!allowed(mode_, to) || (to == Mode::kReconfig && !reconfig_available_)) {
    ++refused_;
    log(ModeEvent{cycle, mode_, to, ModeReason::kRefused});
    return false;
  }
  log(ModeEvent{cycle, mode_, to, why});
  mode_ = to;
  ++transitions_;
  return true;
}

void ModeManager::log(const ModeEvent& e) {
  if (count_ == kEventLogDepth) {
    head_ = (head_ + 1) % kEventLogDepth;  // overwrite the oldest
    --count_;
    ++events_lost_;
  }
  events_[(head_ + count_) % kEventLogDepth] = e;
  ++count_;
}

bool ModeManager::pop_event(ModeEvent* e) {
  if (count_ == 0) {
    return false;
  }
  *e = events_[head_];
  head_ = (head_ + 1) % kEventLogDepth;
  --count_;
  return true;
}

}  // namespace fsw::executive

// The interactive ncurses view of a Console: telemetry table (limit colours, stale marking,
// latched limits marked '!'), command verification list, colour-coded event log and a command
// line with history (Up/Down) at the bottom.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "console/console.hpp"

namespace ground {

class Dashboard {
 public:
  explicit Dashboard(Console* c) : c_(c) {}
  // Runs until the operator quits or should_stop() returns true; calls each_cycle() ~20x/s.
  void run(const std::function<bool()>& should_stop, const std::function<void()>& each_cycle);

 private:
  void draw();
  bool key(int ch);  // returns false to quit
  Console* c_;
  std::string input_;
  std::vector<std::string> history_;
  std::size_t history_pos_ = 0;
  std::string status_;
};

}  // namespace ground

#include "console/dashboard.hpp"

#include <ncurses.h>

#include <cstdio>

#include "console/format.hpp"
#include "console/points.hpp"
#include "io/dds/telecommand.hpp"

namespace ground {

namespace {
enum Colour { kGreen = 1, kYellow, kRed, kCyan, kDim };

int limit_colour(LimitState s) {
  switch (severity(s)) {
    case 0: return kGreen;
    case 1: return kYellow;
    default: return kRed;
  }
}

int severity_colour(int sev) {
  if (sev >= 3) return kRed;
  if (sev == 2) return kYellow;
  if (sev == 0) return kDim;
  return kGreen;
}
}  // namespace

void Dashboard::run(const std::function<bool()>& should_stop, const std::function<void()>& each_cycle) {
  initscr();
  cbreak();
  noecho();
  keypad(stdscr, TRUE);
  timeout(50);
  if (has_colors()) {
    start_color();
    use_default_colors();
    init_pair(kGreen, COLOR_GREEN, -1);
    init_pair(kYellow, COLOR_YELLOW, -1);
    init_pair(kRed, COLOR_RED, -1);
    init_pair(kCyan, COLOR_CYAN, -1);
    init_pair(kDim, COLOR_WHITE, -1);
  }
  bool go = true;
  while (go && !should_stop()) {
    c_->pump();
    each_cycle();
    draw();
    const int ch = getch();
    if (ch != ERR) go = key(ch);
  }
  endwin();
}

bool Dashboard::key(int ch) {
  if (ch == '\n' || ch == KEY_ENTER) {
    if (input_.empty()) return true;
    history_.push_back(input_);
    history_pos_ = history_.size();
    bool quit = false;
    status_ = c_->execute(input_, &quit);
    input_.clear();
    return !quit;
  }
  if (ch == KEY_BACKSPACE || ch == 127 || ch == 8) {
    if (!input_.empty()) input_.pop_back();
  } else if (ch == KEY_UP) {
    if (history_pos_ > 0) input_ = history_[--history_pos_];
  } else if (ch == KEY_DOWN) {
    if (history_pos_ + 1 < history_.size()) input_ = history_[++history_pos_];
    else { history_pos_ = history_.size(); input_.clear(); }
  } else if (ch >= 32 && ch < 127) {
    input_ += static_cast<char>(ch);
  }
  return true;
}

void Dashboard::draw() {
  erase();
  int rows = 0, cols = 0;
  getmaxyx(stdscr, rows, cols);
  const std::int64_t now = now_ns();
  const bool stale = c_->stale(now);
  const auto& latest = c_->latest();
  // Header.
  attron(A_BOLD);
  mvprintw(0, 0, "FORMATION GROUND CONSOLE");
  attroff(A_BOLD);
  if (latest) {
    const auto mode = static_cast<fsw::io::dds::Mode>(latest->mode);
    char t[32];
    printw("  sc %u  mode %s  t=%s  samples %llu  lost %llu", latest->spacecraft_id,
           fsw::interfaces::mode_name(mode), engineering(latest->t, "s", t, sizeof t, 6),
           static_cast<unsigned long long>(c_->telemetry_count()),
           static_cast<unsigned long long>(c_->telemetry_gaps()));
  } else {
    printw("  waiting for telemetry...");
  }
  const auto tlm_rej = c_->telemetry_rejected_total();
  const auto ack_rej = c_->verification().rejected_total();
  if (tlm_rej + ack_rej > 0) {  // not shown as real: see the log for each kind
    attron(COLOR_PAIR(kRed));
    printw("  rejected tlm %llu ack %llu", static_cast<unsigned long long>(tlm_rej),
           static_cast<unsigned long long>(ack_rej));
    attroff(COLOR_PAIR(kRed));
  }
  if (c_->not_in_fleet_total() > 0) {  // ids outside --fleet
    attron(COLOR_PAIR(kRed));
    printw("  not in fleet %llu", static_cast<unsigned long long>(c_->not_in_fleet_total()));
    attroff(COLOR_PAIR(kRed));
  }
  if (stale) {
    attron(COLOR_PAIR(kRed) | A_BOLD);
    printw("  STALE");
    attroff(COLOR_PAIR(kRed) | A_BOLD);
  }
  // Telemetry table: two columns of points, each "name  value unit" with the values in
  // engineering notation right-aligned so that their exponents line up.
  const auto& pts = telemetry_points();
  const int table_rows = std::max(4, rows - 4);
  const int col_w = 36;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const int r = 2 + static_cast<int>(i) % table_rows;
    const int cx = (static_cast<int>(i) / table_rows) * col_w;
    if (cx + col_w > cols / 2 + col_w) break;
    const LimitStatus* ls = c_->limits().status_of(pts[i].name);
    int attr = 0;
    if (stale) attr |= A_DIM;
    if (ls) attr |= COLOR_PAIR(limit_colour(ls->current));
    attron(attr);
    if (latest) {
      char v[32];
      mvprintw(r, cx, "%c%-17s %11s %-3s", (ls && severity(ls->latched) > 0) ? '!' : ' ', pts[i].name.c_str(),
               show_value(pts[i], pts[i].get(*latest), v, sizeof v), show_unit(pts[i]));
    } else {
      mvprintw(r, cx, " %-17s %11s", pts[i].name.c_str(), "---");
    }
    attroff(attr);
  }
  // Right side: the fleet (one row per follower, the selected one marked '>'), the commands,
  // then the event log.
  const int rx = std::min(cols / 2 + 10, std::max(0, cols - 60));
  int r = 2;
  const auto& fleet = c_->fleet().rows();
  const std::vector<std::uint32_t> unheard = c_->fleet().not_heard();  // listed in --fleet, never heard
  const bool show_fleet = fleet.size() + unheard.size() > 1;
  if (show_fleet) {
    attron(A_BOLD);
    mvprintw(r++, rx, "FLEET (select K: detail; @K / @all CMD: command one / all)");
    attroff(A_BOLD);
    for (std::size_t i = 0; i < fleet.size() && r < rows / 2; ++i) {
      const FleetHealth h = c_->fleet().health(fleet[i], now);
      const int col = h == FleetHealth::kLost ? kRed : (h == FleetHealth::kStale ? kYellow : kGreen);
      attron(COLOR_PAIR(col));
      mvprintw(r++, rx, "%c%.*s", fleet[i].id == c_->selected() ? '>' : ' ', std::max(0, cols - rx - 2),
               c_->fleet().row_text(fleet[i], now).c_str());
      attroff(COLOR_PAIR(col));
    }
    for (std::size_t i = 0; i < unheard.size() && r < rows / 2; ++i) {
      attron(COLOR_PAIR(kYellow));
      mvprintw(r++, rx, "%c%.*s", unheard[i] == c_->selected() ? '>' : ' ', std::max(0, cols - rx - 2),
               FleetView::not_heard_text(unheard[i]).c_str());
      attroff(COLOR_PAIR(kYellow));
    }
    ++r;
  }
  attron(A_BOLD);
  mvprintw(r++, rx, "COMMANDS (verification)");
  attroff(A_BOLD);
  const auto& recs = c_->verification().records();
  int shown = 0;
  for (auto it = recs.rbegin(); it != recs.rend() && shown < 8; ++it, ++shown) {
    const auto& rec = it->second;
    const bool bad = rec.last == fsw::io::dds::Stage::kRejected || rec.last == fsw::io::dds::Stage::kFailed ||
                     rec.last == fsw::io::dds::Stage::kTimedOut;
    const int col = bad ? kRed : (rec.final ? kGreen : kYellow);
    attron(COLOR_PAIR(col));
    mvprintw(r++, rx, "%-18.18s %.*s", rec.text.c_str(), std::max(0, cols - rx - 20),
             VerificationTracker::stages_text(rec).c_str());
    attroff(COLOR_PAIR(col));
  }
  r = std::max(r + 1, show_fleet ? r + 1 : 12);
  attron(A_BOLD);
  mvprintw(r++, rx, "EVENTS / LOG");
  attroff(A_BOLD);
  const auto& log = c_->log();
  const int log_rows = rows - 3 - r;
  const int first = std::max(0, static_cast<int>(log.size()) - log_rows);
  for (int i = first; i < static_cast<int>(log.size()); ++i) {
    const auto& l = log[static_cast<std::size_t>(i)];
    attron(COLOR_PAIR(severity_colour(l.severity)));
    mvprintw(r++, rx, "%.*s", std::max(0, cols - rx - 1), l.text.c_str());
    attroff(COLOR_PAIR(severity_colour(l.severity)));
  }
  // Status and command line.
  attron(COLOR_PAIR(kCyan));
  mvprintw(rows - 2, 0, "%.*s", cols - 1, status_.empty() ? command_help().c_str() : status_.c_str());
  attroff(COLOR_PAIR(kCyan));
  mvprintw(rows - 1, 0, "> %s", input_.c_str());
  refresh();
}

}  // namespace ground

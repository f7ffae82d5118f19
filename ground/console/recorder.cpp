#include "console/recorder.hpp"

#include <cerrno>
#include <cstring>

#include "console/points.hpp"
#include "io/dds/telecommand.hpp"

namespace ground {

std::string csv_quote(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string o = "\"";
  for (const char c : s) {
    if (c == '"') o += '"';
    o += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return o + "\"";
}

Recorder::~Recorder() {
  if (f_ != nullptr) std::fclose(f_);
}

bool Recorder::open(const std::string& path, std::string* error) {
  f_ = std::fopen(path.c_str(), "w");
  if (f_ == nullptr) {
    *error = path + ": " + std::strerror(errno);
    return false;
  }
  std::fputs("kind,recv_ns", f_);
  for (const auto& p : telemetry_points()) std::fprintf(f_, ",%s", p.name.c_str());
  std::fputs(",severity,text\n", f_);
  std::fflush(f_);
  return true;
}

void Recorder::telemetry(const Telemetry& t, std::int64_t recv_ns) {
  if (f_ == nullptr) return;
  std::fprintf(f_, "TLM,%lld", static_cast<long long>(recv_ns));
  for (const auto& p : telemetry_points()) std::fprintf(f_, ",%.17g", p.get(t));
  std::fputs(",,\n", f_);
  std::fflush(f_);
  ++rows_;
}

void Recorder::tail_row(const char* kind, std::int64_t recv_ns, double seq, double t, int sev, const std::string& text) {
  std::fprintf(f_, "%s,%lld", kind, static_cast<long long>(recv_ns));
  for (const auto& p : telemetry_points()) {
    if (p.name == "seq") std::fprintf(f_, ",%.17g", seq);
    else if (p.name == "t") std::fprintf(f_, ",%.17g", t);
    else std::fputc(',', f_);
  }
  std::fprintf(f_, ",%d,%s\n", sev, csv_quote(text).c_str());
  std::fflush(f_);
  ++rows_;
}

void Recorder::event(const Event& e, std::int64_t recv_ns) {
  if (f_ == nullptr) return;
  tail_row("EVT", recv_ns, static_cast<double>(e.seq), e.t, e.severity, e.text);
}

void Recorder::ack(const CommandAck& a, std::int64_t recv_ns) {
  if (f_ == nullptr) return;
  namespace fd = fsw::io::dds;
  std::string text = std::string(fd::to_string(static_cast<fd::CommandKind>(a.kind))) + " " +
                     fd::to_string(static_cast<fd::Stage>(a.stage));
  if (a.text[0] != '\0') text += std::string(": ") + a.text;
  tail_row("ACK", recv_ns, static_cast<double>(a.cmd_id), 0.0, a.stage, text);
}

}  // namespace ground

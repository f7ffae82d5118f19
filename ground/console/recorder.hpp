// CSV recording of every telemetry sample, event and acknowledgement, one row each, flushed
// after every row (a killed console loses at most the row being written).
// Columns: kind (TLM/EVT/ACK), recv_ns (console CLOCK_MONOTONIC), then every telemetry point
// (telemetry_points() order), then severity, text. EVT rows fill seq, t; ACK rows fill seq
// (= command id) and severity (= stage).
#pragma once

#include <cstdio>
#include <string>

#include "link/ground_link.hpp"

namespace ground {

class Recorder {
 public:
  Recorder() = default;
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;
  ~Recorder();
  bool open(const std::string& path, std::string* error);
  bool is_open() const { return f_ != nullptr; }
  void telemetry(const Telemetry& t, std::int64_t recv_ns);
  void event(const Event& e, std::int64_t recv_ns);
  void ack(const CommandAck& a, std::int64_t recv_ns);
  std::size_t rows() const { return rows_; }

 private:
  void tail_row(const char* kind, std::int64_t recv_ns, double seq, double t, int severity, const std::string& text);
  std::FILE* f_ = nullptr;
  std::size_t rows_ = 0;
};

std::string csv_quote(const std::string& s);

}  // namespace ground

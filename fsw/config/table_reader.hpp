// Typed, checked reads of one TOML table: every failure is a ConfigError that names the file,
// the key, the value and the accepted range.
#pragma once

#include <toml++/toml.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "config/known_keys.hpp"
#include "config/scenario.hpp"

namespace fsw::config {

// An accepted interval of a number; the bounds may be open, closed or absent (infinite).
struct Range {
  std::optional<double> lo, hi;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const;
  std::string describe() const;  // e.g. "(0, 1000]", "> 0", "any finite value"
};
Range any_finite();
Range positive();                  // > 0
Range negative();                  // < 0
Range non_negative();              // >= 0
Range at_least(double lo);         // >= lo
Range above(double lo);            // > lo
Range open_closed(double lo, double hi);  // (lo, hi]
Range closed(double lo, double hi);       // [lo, hi]

class TableReader {
 public:
  // `table` may be null (the table is absent: every key is then missing). With a schema, a read
  // of a key the schema does not list is a programming error (std::logic_error): a key the
  // parser reads is always one the unknown-key check accepts.
  TableReader(std::string file, std::string table_name, const toml::table* table,
              const TableSchema* schema = nullptr);

  bool present() const { return table_ != nullptr; }  // the table is in the file
  bool has(const char* key) const;
  const toml::node* get(const char* key) const;  // null when absent
  double number(const char* key, const Range& r) const;  // required, finite, in r
  std::optional<double> optional_number(const char* key, const Range& r) const;
  std::int64_t integer(const char* key, const Range& r) const;
  std::optional<std::int64_t> optional_integer(const char* key, const Range& r) const;
  std::optional<bool> optional_boolean(const char* key) const;
  std::optional<std::string> optional_string(const char* key) const;
  template <std::size_t N>
  std::array<double, N> numbers(const char* key, const Range& r) const;
  template <std::size_t N>
  std::optional<std::array<double, N>> optional_numbers(const char* key, const Range& r) const;

  // "<file>: [table].key = <value>: <reason>" for a check across keys (e.g. tf > t0).
  [[noreturn]] void fail(const char* key, const std::string& reason) const;
  const std::string& file() const { return file_; }
  const std::string& table_name() const { return table_name_; }

 private:
  [[noreturn]] void fail_at(const char* key, const toml::node* n, const std::string& reason) const;
  [[noreturn]] void fail_missing(const char* key, const char* what) const;
  double checked_number(const char* key, const toml::node& n, const Range& r) const;
  // The longest array a scenario key holds: one number per thruster ([thrusters].scale_error).
  static constexpr std::size_t kMaxArrayLength = 12;
  std::array<double, kMaxArrayLength> array_of(const char* key, std::size_t n, const Range& r) const;

  std::string file_;
  std::string table_name_;
  const toml::table* table_;
  const TableSchema* schema_;
};

template <std::size_t N>
std::array<double, N> TableReader::numbers(const char* key, const Range& r) const {
  static_assert(N <= kMaxArrayLength);
  const std::array<double, kMaxArrayLength> a = array_of(key, N, r);
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = a[i];
  return out;
}

template <std::size_t N>
std::optional<std::array<double, N>> TableReader::optional_numbers(const char* key, const Range& r) const {
  if (!has(key)) return std::nullopt;
  return numbers<N>(key, r);
}

// The file parsed, or a ConfigError naming it.
toml::table parse_toml_file(const std::string& path);

}  // namespace fsw::config

#include "config/table_reader.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <utility>

namespace fsw::config {
namespace {

// The shortest of %.15g .. %.17g that reads back as v (0.0168, not 0.016799999999999999).
std::string format_number(double v) {
  char buf[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

// The value as the file spells it (near enough): nan, inf, 1e+300, "text", an array ...
std::string show(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) return format_number(f->get());
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* s = n.as_string()) return "\"" + s->get() + "\"";
  if (n.is_array()) return "an array";
  if (n.is_table()) return "a table";
  return "a date/time";
}

}  // namespace

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo && (lo_open ? !(v > *lo) : !(v >= *lo))) return false;
  if (hi && (hi_open ? !(v < *hi) : !(v <= *hi))) return false;
  return true;
}

std::string Range::describe() const {
  if (lo && hi) {
    return std::string(lo_open ? "(" : "[") + format_number(*lo) + ", " + format_number(*hi) +
           (hi_open ? ")" : "]");
  }
  if (lo) return std::string(lo_open ? "> " : ">= ") + format_number(*lo);
  if (hi) return std::string(hi_open ? "< " : "<= ") + format_number(*hi);
  return "any finite value";
}

Range any_finite() { return Range{}; }
Range positive() { return above(0.0); }
Range negative() { return Range{std::nullopt, 0.0, false, true}; }
Range non_negative() { return at_least(0.0); }
Range at_least(double lo) { return Range{lo, std::nullopt, false, false}; }
Range above(double lo) { return Range{lo, std::nullopt, true, false}; }
Range open_closed(double lo, double hi) { return Range{lo, hi, true, false}; }
Range closed(double lo, double hi) { return Range{lo, hi, false, false}; }

TableReader::TableReader(std::string file, std::string table_name, const toml::table* table,
                         const TableSchema* schema)
    : file_(std::move(file)), table_name_(std::move(table_name)), table_(table), schema_(schema) {}

const toml::node* TableReader::get(const char* key) const {
  if (schema_ != nullptr && !schema_->accepts(key)) {
    throw std::logic_error("[" + table_name_ + "]." + key + " is read but not in the table's schema");
  }
  return table_ == nullptr ? nullptr : table_->get(key);
}

bool TableReader::has(const char* key) const { return get(key) != nullptr; }

void TableReader::fail(const char* key, const std::string& reason) const { fail_at(key, get(key), reason); }

void TableReader::fail_at(const char* key, const toml::node* n, const std::string& reason) const {
  throw ConfigError(file_ + ": [" + table_name_ + "]." + key + (n ? " = " + show(*n) : "") + ": " + reason);
}

void TableReader::fail_missing(const char* key, const char* what) const {
  throw ConfigError(file_ + ": [" + table_name_ + "]." + key + ": missing (required: " + what + ")");
}

double TableReader::checked_number(const char* key, const toml::node& n, const Range& r) const {
  std::optional<double> v;
  if (const auto* f = n.as_floating_point()) v = f->get();
  if (const auto* i = n.as_integer()) v = static_cast<double>(i->get());
  if (!v) fail_at(key, &n, "wrong type, expected a number (accepted: " + r.describe() + ")");
  if (!std::isfinite(*v)) fail_at(key, &n, "not a finite number (accepted: " + r.describe() + ")");
  if (!r.contains(*v)) fail_at(key, &n, "out of range (accepted: " + r.describe() + ")");
  return *v;
}

double TableReader::number(const char* key, const Range& r) const {
  const toml::node* n = get(key);
  if (n == nullptr) fail_missing(key, ("a number, " + r.describe()).c_str());
  return checked_number(key, *n, r);
}

std::optional<double> TableReader::optional_number(const char* key, const Range& r) const {
  if (!has(key)) return std::nullopt;
  return number(key, r);
}

std::int64_t TableReader::integer(const char* key, const Range& r) const {
  const toml::node* n = get(key);
  if (n == nullptr) fail_missing(key, ("an integer, " + r.describe()).c_str());
  const auto* i = n->as_integer();
  if (i == nullptr) fail(key, "wrong type, expected an integer (accepted: " + r.describe() + ")");
  if (!r.contains(static_cast<double>(i->get()))) fail(key, "out of range (accepted: " + r.describe() + ")");
  return i->get();
}

std::optional<std::int64_t> TableReader::optional_integer(const char* key, const Range& r) const {
  if (!has(key)) return std::nullopt;
  return integer(key, r);
}

std::optional<bool> TableReader::optional_boolean(const char* key) const {
  const toml::node* n = get(key);
  if (n == nullptr) return std::nullopt;
  const auto* b = n->as_boolean();
  if (b == nullptr) fail(key, "wrong type, expected true or false");
  return b->get();
}

std::optional<std::string> TableReader::optional_string(const char* key) const {
  const toml::node* n = get(key);
  if (n == nullptr) return std::nullopt;
  const auto* s = n->as_string();
  if (s == nullptr) fail(key, "wrong type, expected a string");
  return s->get();
}

std::array<double, TableReader::kMaxArrayLength> TableReader::array_of(const char* key, std::size_t count,
                                                                       const Range& r) const {
  const std::string what = "an array of " + std::to_string(count) + " numbers, each " + r.describe();
  const toml::node* n = get(key);
  if (n == nullptr) fail_missing(key, what.c_str());
  const toml::array* a = n->as_array();
  if (a == nullptr || a->size() != count) fail(key, "expected " + what);
  std::array<double, kMaxArrayLength> out{};
  for (std::size_t i = 0; i < count; ++i) {
    const std::string element = std::string(key) + "[" + std::to_string(i) + "]";
    out[i] = checked_number(element.c_str(), *a->get(i), r);
  }
  return out;
}

toml::table parse_toml_file(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw ConfigError(path + ": cannot open the scenario file");
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw ConfigError(path + ": " + std::string(e.description()) + " (line " + std::to_string(where.line) +
                      ", column " + std::to_string(where.column) + ")");
  }
}

}  // namespace fsw::config

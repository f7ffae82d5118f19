#include "config/known_keys.hpp"

#include <algorithm>
#include <limits>
#include <vector>

#include "config/scenario.hpp"

namespace fsw::config {
namespace {

// Built by appending: GCC 12's -Wrestrict misfires on `"[" + std::string(...)` at -O3.
std::string joined(std::string_view table, std::string_view key) {
  std::string out(table);
  if (!out.empty()) out += '.';
  out += key;
  return out;
}

std::string bracketed(std::string_view name) {
  std::string out = "[";
  out += name;
  out += ']';
  return out;
}

// "[fsw].mass" for a key, "[fsw.pd]" for a table; a key outside any table as it is.
std::string shown(std::string_view table, std::string_view key, bool is_table) {
  if (is_table) return bracketed(joined(table, key));
  if (table.empty()) return std::string(key);
  std::string out = bracketed(table);
  out += '.';
  out += key;
  return out;
}

std::string_view last_part(std::string_view name) {
  const std::size_t dot = name.rfind('.');
  return dot == std::string_view::npos ? name : name.substr(dot + 1);
}

std::string_view parent_of(std::string_view name) {
  const std::size_t dot = name.rfind('.');
  return dot == std::string_view::npos ? std::string_view{} : name.substr(0, dot);
}

// Every table other than `table` that accepts the key `name` (or, for a table, every schema
// table of that last name elsewhere: [pd] -> [fsw.pd]), joined with " or ".
std::string elsewhere(std::span<const TableSchema> schema, std::string_view table, std::string_view name,
                      bool is_table) {
  std::string out;
  for (const TableSchema& t : schema) {
    const bool match = is_table ? last_part(t.name) == name && parent_of(t.name) != table
                                : t.name != table && t.accepts(name);
    if (!match) continue;
    if (!out.empty()) out += " or ";
    out += is_table ? bracketed(t.name) : shown(t.name, name, false);
  }
  return out;
}

// The name of `table` (its keys and its sub-tables; the file's tables for "") nearest to `name`.
std::string nearest_in(std::span<const TableSchema> schema, std::string_view table, std::string_view name) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  const auto consider = [&](std::string_view candidate, bool is_table) {
    const std::size_t d = edit_distance(name, candidate);
    if (d < best_d) {
      best_d = d;
      best = shown(table, candidate, is_table);
    }
  };
  if (const TableSchema* t = find_table(schema, table)) {
    for (const std::string_view k : t->keys) consider(k, false);
  }
  for (const TableSchema& t : schema) {
    if (parent_of(t.name) == table) consider(last_part(t.name), true);
  }
  return best;
}

struct Unknown {
  std::size_t line = 0;
  std::string text;
};

Unknown describe(const std::string& file, std::span<const TableSchema> schema, std::string_view table,
                 std::string_view name, const toml::node& n) {
  const bool is_table = n.is_table() || n.is_array_of_tables();
  std::string hint = elsewhere(schema, table, name, is_table);
  if (hint.empty()) hint = nearest_in(schema, table, name);
  const std::size_t line = n.source().begin.line;
  std::string text = file;
  text += ": ";
  text += shown(table, name, is_table);
  text += is_table ? ": unknown table" : ": unknown key";
  if (!hint.empty()) {
    text += " (did you mean ";
    text += hint;
    text += "?)";
  }
  if (line > 0) {
    text += " (line ";
    text += std::to_string(line);
    text += ')';
  }
  return {line, std::move(text)};
}

void collect(const std::string& file, std::span<const TableSchema> schema, const toml::table& t,
             std::string_view name, std::vector<Unknown>* out) {
  const TableSchema* self = find_table(schema, name);
  for (const auto& [k, node] : t) {
    const std::string_view key = k.str();
    if (self != nullptr && self->accepts(key)) continue;
    if (const TableSchema* sub = find_table(schema, joined(name, key))) {
      if (const toml::table* st = node.as_table()) collect(file, schema, *st, sub->name, out);
      if (const toml::array* a = node.as_array(); a != nullptr && a->is_array_of_tables()) {
        for (const toml::node& e : *a) collect(file, schema, *e.as_table(), sub->name, out);  // [[faults]]
      }
      continue;  // a schema table that is neither: the reader reports the type
    }
    out->push_back(describe(file, schema, name, key, node));
  }
}

}  // namespace

bool TableSchema::accepts(std::string_view key) const {
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // Three rows of the dynamic programme: d[i][j] = distance of a[0, i) and b[0, j).
  std::vector<std::size_t> before(b.size() + 1), prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitute = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, substitute});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) cur[j] = std::min(cur[j], before[j - 2] + 1);
    }
    std::swap(before, prev);
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string_view nearest_name(std::string_view name, std::span<const std::string_view> candidates) {
  std::string_view best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const std::string_view c : candidates) {
    const std::size_t d = edit_distance(name, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

const TableSchema* find_table(std::span<const TableSchema> schema, std::string_view name) {
  for (const TableSchema& t : schema) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

void reject_unknown(const std::string& file, const toml::table& root, std::span<const TableSchema> schema) {
  std::vector<Unknown> unknown;
  collect(file, schema, root, "", &unknown);
  if (unknown.empty()) return;
  // toml++ keeps a table's keys sorted: report the one written first.
  const auto first = std::min_element(unknown.begin(), unknown.end(),
                                      [](const Unknown& a, const Unknown& b) { return a.line < b.line; });
  std::string text = first->text;
  if (unknown.size() > 1) text += " (and " + std::to_string(unknown.size() - 1) + " more unknown)";
  throw ConfigError(text);
}

}  // namespace fsw::config

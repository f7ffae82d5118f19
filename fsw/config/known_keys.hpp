// The tables and keys a configuration file may hold, checked before any value is read: a table
// or key the schema does not name is a ConfigError naming the file, the table, the key and the
// nearest accepted name, so a misspelt `stale_limt = 5` or `[recofiguration]` stops the program
// at start-up instead of letting it fly on a default. Start-up code only (toml++, exceptions).
#pragma once

#include <toml++/toml.h>

#include <cstddef>
#include <span>
#include <string>
#include <string_view>

namespace fsw::config {

// One table of a file: its name ("fsw", or "fsw.pd" for a table inside [fsw]) and its keys; an
// array of tables ([[faults]]) has one schema for every entry.
struct TableSchema {
  std::string_view name;
  std::span<const std::string_view> keys;
  bool accepts(std::string_view key) const;
};

// Optimal-string-alignment distance (Levenshtein with adjacent transpositions, each edit 1):
// "stale_limt" -> "stale_limit" 1, "reconfiguartion" -> "reconfiguration" 1.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate nearest to `name` by edit_distance (the first of equals); empty without any.
std::string_view nearest_name(std::string_view name, std::span<const std::string_view> candidates);

// The schema table called `name`, or null.
const TableSchema* find_table(std::span<const TableSchema> schema, std::string_view name);

// Throws ConfigError for the first table or key of `root` (in file order) that `schema` does
// not accept:
//   "<file>: [fsw].stale_limt: unknown key (did you mean [fsw].stale_limit?) (line 12)"
//   "<file>: [recofiguration]: unknown table (did you mean [reconfiguration]?) (line 30)"
//   "<file>: [sil].mass: unknown key (did you mean [fsw].mass or [vehicle].mass?) (line 15)"
// A key that another table accepts is pointed there; otherwise the suggestion is the name of
// the same table (or, for a table, of the file) nearest by edit_distance. A node of a schema
// table that is not a table is left to the reader, which reports its type.
void reject_unknown(const std::string& file, const toml::table& root, std::span<const TableSchema> schema);

}  // namespace fsw::config

// The parser of [[faults]] (fsw/config/fault_table.hpp), for load_sil_scenario only: it needs
// toml++, which the public scenario header keeps out.
#pragma once

#include <toml++/toml.h>

#include <string>
#include <vector>

#include "config/fault_table.hpp"
#include "config/known_keys.hpp"

namespace fsw::config {

// The [[faults]] array of `root` (absent: none), each entry checked against `followers`
// ([fleet].followers). Throws ConfigError naming the file, the entry ("[faults[i]].key", i from
// 0 in file order), the value and the accepted range.
std::vector<FaultEntry> parse_faults(const std::string& file, const toml::table& root, int followers,
                                     const TableSchema* schema);

}  // namespace fsw::config

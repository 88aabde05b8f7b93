// Typed, path-tracking access to TOML scenario files (toml++), the TOML twin of json_fields.hpp.
// Every accessor throws FieldError naming the dotted field path and the reason; the plant's
// scenario loader and dp-sim's scenario loader share them, so both refuse a file the same way.
#pragma once

#include <toml++/toml.h>

#include <initializer_list>
#include <optional>
#include <string>

#include "sim_host/plant/core/load_result.hpp"

namespace dp::plant::io {

/// "table.key", or "key" at the root.
std::string join(const std::string& table, const std::string& key);

/// The sub-table `key` of root: nullptr when absent, FieldError when it is not a table.
const toml::table* optional_table(const toml::table& root, const std::string& key);
/// As optional_table, FieldError "missing table" when absent.
const toml::table& required_table(const toml::table& root, const std::string& key);

/// A finite number (integer or float) at t.key (t is named tname in messages); `fallback` when
/// absent, FieldError "missing field" when absent without one.
double number(const toml::table& t, const std::string& tname, const std::string& key,
              std::optional<double> fallback = std::nullopt);
/// A string at t.key, with the same rules.
std::string text(const toml::table& t, const std::string& tname, const std::string& key,
                 std::optional<std::string> fallback = std::nullopt);

/// v if v > 0, else FieldError(field, "must be positive").
double positive(double v, const std::string& field);
/// v if v >= 0, else FieldError(field, "must not be negative").
double non_negative(double v, const std::string& field);

/// FieldError(tname.key, "unknown field") for the first key of t not in `allowed` (a typo in a
/// file is refused, never ignored). O(keys * allowed).
void only_keys(const toml::table& t, const std::string& tname,
               std::initializer_list<const char*> allowed);

}  // namespace dp::plant::io

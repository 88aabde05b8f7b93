// Typed, path-tracking access to TOML files (toml++), the TOML twin of json_fields.hpp.
// Every accessor throws FieldError naming the dotted field path and the reason; the loader's
// catch turns it into a LoadError with the line of that field in the file (load_error below), so
// every refusal of every TOML loader carries its line without each throw site knowing it. The
// plant's, dp-sim's, the fault timeline's and the capability study's loaders share them, so all
// refuse a file the same way.
#pragma once

#include <toml++/toml.h>

#include <initializer_list>
#include <optional>
#include <string>

#include "sim_host/plant/core/load_result.hpp"

namespace dp::plant::io {

/// "table.key", or "key" at the root.
std::string join(const std::string& table, const std::string& key);

/// The 1-based line of the value at `field` (a dotted path with [i] indexes, as FieldError names
/// it: "thrust.schedule[2].time_s") in root; for a missing key, the line of the nearest enclosing
/// table or array below the root. 0 when there is none (the root itself, or a value built in
/// code, such as a --set override). O(path length x table size).
std::size_t line_of(const toml::table& root, const std::string& field);
/// line_of in the file at `path`, parsed again: for a check made after the loader returned (a
/// study's thruster names against the vessel package). 0 if the file cannot be parsed.
std::size_t line_in_file(const std::string& path, const std::string& field);
/// The refusal of `file` for a check made after loading: field, reason and line_in_file.
LoadError refusal_in_file(const std::string& file, const std::string& field, std::string reason);
/// The refusal of `file` for a FieldError thrown while reading root: field, reason and line_of.
LoadError load_error(const std::string& file, const toml::table& root, const FieldError& e);
/// The refusal of `file` for a TOML syntax error: "TOML parse error at line L, column C: ...".
LoadError parse_error(const std::string& file, const toml::parse_error& e);

/// The finite number (integer or float) n holds; FieldError(field, ...) otherwise.
double number_at(const toml::node& n, const std::string& field);
/// The string n holds; FieldError(field, "expected a string") otherwise.
std::string text_at(const toml::node& n, const std::string& field);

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

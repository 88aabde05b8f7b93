// Typed, path-tracking access to JSON data files. Every accessor throws FieldError naming the
// dotted field path and the reason, so a loader reports exactly what is wrong and where.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim_host/plant/core/types.hpp"

namespace dp::plant::io {

using Json = nlohmann::json;

// Parses a whole file; throws FieldError("", reason) if it cannot be opened or parsed.
Json parse_json_file(const std::string& path);

std::string child_path(const std::string& path, const std::string& key);
std::string index_path(const std::string& path, std::size_t index);

const Json& require(const Json& object, const std::string& key, const std::string& path);
bool has(const Json& object, const std::string& key);

double as_number(const Json& j, const std::string& path);
int as_int(const Json& j, const std::string& path);
std::string as_string(const Json& j, const std::string& path);
bool as_bool(const Json& j, const std::string& path);
std::vector<double> as_vector(const Json& j, const std::string& path);
Vector3 as_vector3(const Json& j, const std::string& path);
Matrix6 as_matrix6(const Json& j, const std::string& path);
Eigen::MatrixXd as_matrix(const Json& j, const std::string& path);

double number(const Json& object, const std::string& key, const std::string& path);
std::string string(const Json& object, const std::string& key, const std::string& path);

// A documented parameter {"value": ..., "source": "...", "unit": "..."}: returns the value
// after checking that a non-empty source is given (every vessel parameter names its origin).
const Json& sourced(const Json& object, const std::string& key, const std::string& path);

double require_positive(double value, const std::string& path);
double require_non_negative(double value, const std::string& path);

}  // namespace dp::plant::io

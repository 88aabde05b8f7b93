#include "sim_host/plant/io/json_fields.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "sim_host/plant/core/load_result.hpp"

namespace dp::plant::io {

Json parse_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw FieldError("", "cannot open file");
  }
  try {
    return Json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw FieldError("", std::string("JSON parse error: ") + e.what());
  }
}

std::string child_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string index_path(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

bool has(const Json& object, const std::string& key) {
  return object.is_object() && object.contains(key);
}

const Json& require(const Json& object, const std::string& key, const std::string& path) {
  if (!object.is_object()) {
    throw FieldError(path, "expected an object");
  }
  auto it = object.find(key);
  if (it == object.end()) {
    throw FieldError(child_path(path, key), "missing field");
  }
  return *it;
}

double as_number(const Json& j, const std::string& path) {
  if (!j.is_number()) {
    throw FieldError(path, std::string("expected a number, got ") + j.type_name());
  }
  const double v = j.get<double>();
  if (!std::isfinite(v)) {
    throw FieldError(path, "not a finite number");
  }
  return v;
}

int as_int(const Json& j, const std::string& path) {
  if (!j.is_number_integer()) {
    throw FieldError(path, std::string("expected an integer, got ") + j.type_name());
  }
  return j.get<int>();
}

std::string as_string(const Json& j, const std::string& path) {
  if (!j.is_string()) {
    throw FieldError(path, std::string("expected a string, got ") + j.type_name());
  }
  return j.get<std::string>();
}

bool as_bool(const Json& j, const std::string& path) {
  if (!j.is_boolean()) {
    throw FieldError(path, std::string("expected true or false, got ") + j.type_name());
  }
  return j.get<bool>();
}

std::vector<double> as_vector(const Json& j, const std::string& path) {
  if (!j.is_array()) {
    throw FieldError(path, std::string("expected an array, got ") + j.type_name());
  }
  std::vector<double> out;
  out.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    out.push_back(as_number(j[i], index_path(path, i)));
  }
  return out;
}

Vector3 as_vector3(const Json& j, const std::string& path) {
  const auto v = as_vector(j, path);
  if (v.size() != 3) {
    throw FieldError(path, "expected 3 numbers, got " + std::to_string(v.size()));
  }
  return Vector3(v[0], v[1], v[2]);
}

Eigen::MatrixXd as_matrix(const Json& j, const std::string& path) {
  if (!j.is_array() || j.empty()) {
    throw FieldError(path, "expected a non-empty array of rows");
  }
  const std::size_t rows = j.size();
  std::size_t cols = 0;
  Eigen::MatrixXd m;
  for (std::size_t r = 0; r < rows; ++r) {
    const auto row = as_vector(j[r], index_path(path, r));
    if (r == 0) {
      cols = row.size();
      if (cols == 0) {
        throw FieldError(path, "empty row");
      }
      m.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    } else if (row.size() != cols) {
      throw FieldError(index_path(path, r), "row length " + std::to_string(row.size()) +
                                                " differs from the first row's " +
                                                std::to_string(cols));
    }
    for (std::size_t c = 0; c < cols; ++c) {
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = row[c];
    }
  }
  return m;
}

Matrix6 as_matrix6(const Json& j, const std::string& path) {
  const Eigen::MatrixXd m = as_matrix(j, path);
  if (m.rows() != 6 || m.cols() != 6) {
    std::ostringstream s;
    s << "expected a 6x6 matrix, got " << m.rows() << "x" << m.cols();
    throw FieldError(path, s.str());
  }
  return m;
}

double number(const Json& object, const std::string& key, const std::string& path) {
  return as_number(require(object, key, path), child_path(path, key));
}

std::string string(const Json& object, const std::string& key, const std::string& path) {
  return as_string(require(object, key, path), child_path(path, key));
}

const Json& sourced(const Json& object, const std::string& key, const std::string& path) {
  const Json& p = require(object, key, path);
  const std::string here = child_path(path, key);
  if (!p.is_object()) {
    throw FieldError(
        here, "expected {\"value\": ..., \"source\": \"...\"}, got " + std::string(p.type_name()));
  }
  const std::string source = string(p, "source", here);
  if (source.empty()) {
    throw FieldError(child_path(here, "source"), "empty source");
  }
  return require(p, "value", here);
}

double require_positive(double value, const std::string& path) {
  if (!(value > 0.0)) {
    throw FieldError(path, "must be positive, got " + std::to_string(value));
  }
  return value;
}

double require_non_negative(double value, const std::string& path) {
  if (!(value >= 0.0)) {
    throw FieldError(path, "must not be negative, got " + std::to_string(value));
  }
  return value;
}

}  // namespace dp::plant::io

#include "sim_host/plant/io/toml_fields.hpp"

#include <cmath>

namespace dp::plant::io {

std::string join(const std::string& table, const std::string& key) {
  return table.empty() ? key : table + "." + key;
}

const toml::table* optional_table(const toml::table& root, const std::string& key) {
  const toml::node* n = root.get(key);
  if (n == nullptr) return nullptr;
  const toml::table* t = n->as_table();
  if (t == nullptr) throw FieldError(key, "expected a table");
  return t;
}

const toml::table& required_table(const toml::table& root, const std::string& key) {
  const toml::table* t = optional_table(root, key);
  if (t == nullptr) throw FieldError(key, "missing table");
  return *t;
}

double number(const toml::table& t, const std::string& tname, const std::string& key,
              std::optional<double> fallback) {
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    if (fallback) return *fallback;
    throw FieldError(join(tname, key), "missing field");
  }
  double v = 0.0;
  if (const auto* i = n->as_integer()) {
    v = static_cast<double>(i->get());
  } else if (const auto* f = n->as_floating_point()) {
    v = f->get();
  } else {
    throw FieldError(join(tname, key), "expected a number");
  }
  if (!std::isfinite(v)) throw FieldError(join(tname, key), "must be finite");
  return v;
}

std::string text(const toml::table& t, const std::string& tname, const std::string& key,
                 std::optional<std::string> fallback) {
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    if (fallback) return *fallback;
    throw FieldError(join(tname, key), "missing field");
  }
  if (const auto* s = n->as_string()) return s->get();
  throw FieldError(join(tname, key), "expected a string");
}

double positive(double v, const std::string& field) {
  if (!(v > 0.0)) throw FieldError(field, "must be positive");
  return v;
}

double non_negative(double v, const std::string& field) {
  if (!(v >= 0.0)) throw FieldError(field, "must not be negative");
  return v;
}

void only_keys(const toml::table& t, const std::string& tname,
               std::initializer_list<const char*> allowed) {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok) throw FieldError(join(tname, key), "unknown field");
  }
}

}  // namespace dp::plant::io

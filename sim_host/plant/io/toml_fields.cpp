#include "sim_host/plant/io/toml_fields.hpp"

#include <cmath>
#include <utility>

namespace dp::plant::io {

std::string join(const std::string& table, const std::string& key) {
  return table.empty() ? key : table + "." + key;
}

std::size_t line_of(const toml::table& root, const std::string& field) {
  std::string path = field;
  while (!path.empty()) {
    const toml::node_view<const toml::node> v = root.at_path(path);
    if (v) {
      // A value from elsewhere (a --set override, parsed on its own) has no line in this file.
      const toml::source_region& where = v.node()->source();
      const auto& file = root.source().path;
      if (!where.path || !file || *where.path != *file) {
        return 0;
      }
      return where.begin.line;
    }
    // The key is not there: look at what should hold it.
    const std::size_t cut = path.find_last_of(".[");
    path = cut == std::string::npos ? std::string{} : path.substr(0, cut);
  }
  return 0;
}

std::size_t line_in_file(const std::string& path, const std::string& field) {
  try {
    return line_of(toml::parse_file(path), field);
  } catch (const toml::parse_error&) {
    return 0;
  }
}

LoadError refusal_in_file(const std::string& file, const std::string& field, std::string reason) {
  return LoadError{file, field, std::move(reason), line_in_file(file, field)};
}

LoadError load_error(const std::string& file, const toml::table& root, const FieldError& e) {
  return LoadError{file, e.field(), e.reason(), line_of(root, e.field())};
}

LoadError parse_error(const std::string& file, const toml::parse_error& e) {
  const toml::source_position p = e.source().begin;
  if (p.line == 0) {  // nothing was read: a missing or unreadable file, not a syntax error
    return LoadError{file, "", "cannot read the file (" + std::string(e.description()) + ")"};
  }
  return LoadError{file, "",
                   "TOML parse error at line " + std::to_string(p.line) + ", column " +
                       std::to_string(p.column) + ": " + std::string(e.description())};
}

double number_at(const toml::node& n, const std::string& field) {
  double v = 0.0;
  if (const auto* i = n.as_integer()) {
    v = static_cast<double>(i->get());
  } else if (const auto* f = n.as_floating_point()) {
    v = f->get();
  } else {
    throw FieldError(field, "expected a number");
  }
  if (!std::isfinite(v)) {
    throw FieldError(field, "must be finite");
  }
  return v;
}

std::string text_at(const toml::node& n, const std::string& field) {
  if (const auto* s = n.as_string()) {
    return s->get();
  }
  throw FieldError(field, "expected a string");
}

const toml::table* optional_table(const toml::table& root, const std::string& key) {
  const toml::node* n = root.get(key);
  if (n == nullptr) {
    return nullptr;
  }
  const toml::table* t = n->as_table();
  if (t == nullptr) {
    throw FieldError(key, "expected a table");
  }
  return t;
}

const toml::table& required_table(const toml::table& root, const std::string& key) {
  const toml::table* t = optional_table(root, key);
  if (t == nullptr) {
    throw FieldError(key, "missing table");
  }
  return *t;
}

double number(const toml::table& t, const std::string& tname, const std::string& key,
              std::optional<double> fallback) {
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    if (fallback) {
      return *fallback;
    }
    throw FieldError(join(tname, key), "missing field");
  }
  return number_at(*n, join(tname, key));
}

std::string text(const toml::table& t, const std::string& tname, const std::string& key,
                 std::optional<std::string> fallback) {
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    if (fallback) {
      return *fallback;
    }
    throw FieldError(join(tname, key), "missing field");
  }
  return text_at(*n, join(tname, key));
}

double positive(double v, const std::string& field) {
  if (!(v > 0.0)) {
    throw FieldError(field, "must be positive");
  }
  return v;
}

double non_negative(double v, const std::string& field) {
  if (!(v >= 0.0)) {
    throw FieldError(field, "must not be negative");
  }
  return v;
}

void only_keys(const toml::table& t, const std::string& tname,
               std::initializer_list<const char*> allowed) {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    bool ok = false;
    for (const char* a : allowed) {
      ok = ok || key == a;
    }
    if (!ok) {
      throw FieldError(join(tname, key), "unknown field");
    }
  }
}

}  // namespace dp::plant::io

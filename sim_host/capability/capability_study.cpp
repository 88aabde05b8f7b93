#include "sim_host/capability/capability_study.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "sim_host/plant/io/toml_fields.hpp"

namespace dp::capability {
namespace {

using plant::FieldError;
using plant::io::join;
using plant::io::number;
using plant::io::only_keys;
using plant::io::optional_table;
using plant::io::positive;
using plant::io::required_table;
using plant::io::text;

std::string relative_to(const std::filesystem::path& base, const std::string& p) {
  const std::filesystem::path q(p);
  return (q.is_absolute() ? q : base / q).lexically_normal().string();
}

bool flag(const toml::table& t, const std::string& tname, const std::string& key, bool fallback) {
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    return fallback;
  }
  if (const auto* b = n->as_boolean()) {
    return b->get();
  }
  throw FieldError(join(tname, key), "expected true or false");
}

std::vector<double> directions(const toml::table& env) {
  const toml::node* list = env.get("directions_deg");
  const toml::node* step = env.get("directions_step_deg");
  if ((list == nullptr) == (step == nullptr)) {
    throw FieldError("environment.directions_deg",
                     "give exactly one of directions_deg (a list) or directions_step_deg");
  }
  std::vector<double> out;
  if (step != nullptr) {
    const double s = positive(number(env, "environment", "directions_step_deg"),
                              "environment.directions_step_deg");
    const double n = 360.0 / s;
    if (std::abs(n - std::round(n)) > 1e-9 || n > 360.0) {
      throw FieldError("environment.directions_step_deg",
                       "must divide 360 deg into at most 360 directions");
    }
    for (int k = 0; k < static_cast<int>(std::round(n)); ++k) {
      out.push_back(k * s);
    }
    return out;
  }
  const toml::array* a = list->as_array();
  if (a == nullptr || a->empty()) {
    throw FieldError("environment.directions_deg", "expected a non-empty array of numbers");
  }
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto v = (*a)[i].value<double>();
    const std::string f = "environment.directions_deg[" + std::to_string(i) + "]";
    if (!v || !std::isfinite(*v) || *v < 0.0 || *v >= 360.0) {
      throw FieldError(f, "expected a number in [0, 360)");
    }
    if (!out.empty() && *v <= out.back()) {
      throw FieldError(f, "directions must be ascending");
    }
    out.push_back(*v);
  }
  return out;
}

CapabilityStudy parse(const toml::table& root, const std::string& path) {
  only_keys(root, "",
            {"format", "name", "description", "vessel", "hydrodynamics", "environment", "level1",
             "level3", "failures"});
  if (text(root, "", "format") != "dp-capability study 1") {
    throw FieldError("format", "expected \"dp-capability study 1\"");
  }
  CapabilityStudy s;
  s.file = path;
  s.name = text(root, "", "name");
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  s.vessel_dir = relative_to(base, text(root, "", "vessel"));
  s.hydrodynamics_file = relative_to(base, text(root, "", "hydrodynamics"));

  const toml::table& env = required_table(root, "environment");
  only_keys(env, "environment",
            {"directions_deg", "directions_step_deg", "spectrum", "gamma", "period",
             "min_frequency_factor", "max_frequency_factor"});
  s.directions_deg = directions(env);
  const std::string spec = text(env, "environment", "spectrum", std::string("jonswap"));
  if (spec == "jonswap") {
    s.spectrum.type = plant::WaveSpectrumType::kJonswap;
  } else if (spec == "pm") {
    s.spectrum.type = plant::WaveSpectrumType::kPiersonMoskowitz;
  } else {
    throw FieldError("environment.spectrum", "unknown spectrum \"" + spec + "\" (jonswap, pm)");
  }
  s.spectrum.gamma = positive(number(env, "environment", "gamma", 3.3), "environment.gamma");
  if (text(env, "environment", "period", std::string("peak")) != "peak") {
    throw FieldError("environment.period", "only \"peak\" (the table's T read as Tp) is supported");
  }
  s.min_frequency_factor = positive(number(env, "environment", "min_frequency_factor", 0.4),
                                    "environment.min_frequency_factor");
  s.max_frequency_factor = number(env, "environment", "max_frequency_factor", 3.5);
  if (!(s.max_frequency_factor > s.min_frequency_factor)) {
    throw FieldError("environment.max_frequency_factor", "must exceed min_frequency_factor");
  }

  if (const toml::table* l1 = optional_table(root, "level1")) {
    only_keys(*l1, "level1", {"max_relative_residual", "resolution"});
    if (l1->get("max_relative_residual") != nullptr) {
      s.max_relative_residual = number(*l1, "level1", "max_relative_residual");
      if (!(s.max_relative_residual > 0.0 && s.max_relative_residual < 0.1)) {
        throw FieldError("level1.max_relative_residual", "must be in (0, 0.1)");
      }
    }
    s.resolution = number(*l1, "level1", "resolution", 0.01);
    if (!(s.resolution >= 1e-4 && s.resolution <= 0.5)) {
      throw FieldError("level1.resolution", "must be in [1e-4, 0.5]");
    }
  }

  if (const toml::table* l3 = optional_table(root, "level3")) {
    only_keys(*l3, "level3",
              {"scenario", "duration_s", "settle_s", "failure_time_s", "seeds",
               "footprint_radius_m", "heading_band_deg", "transient_excursion_m"});
    CapabilityStudy::Level3& L = s.level3;
    L.given = true;
    L.scenario_file = relative_to(base, text(*l3, "level3", "scenario"));
    L.duration_s = positive(number(*l3, "level3", "duration_s", L.duration_s), "level3.duration_s");
    L.settle_s = positive(number(*l3, "level3", "settle_s", L.settle_s), "level3.settle_s");
    L.failure_time_s = positive(number(*l3, "level3", "failure_time_s", L.failure_time_s),
                                "level3.failure_time_s");
    if (!(L.settle_s < L.failure_time_s && L.failure_time_s < L.duration_s)) {
      throw FieldError("level3.failure_time_s", "must lie between settle_s and duration_s");
    }
    if (const toml::node* sd = l3->get("seeds")) {
      const toml::array* a = sd->as_array();
      if (a == nullptr || a->empty()) {
        throw FieldError("level3.seeds", "expected a non-empty array of integers");
      }
      L.seeds.clear();
      for (std::size_t i = 0; i < a->size(); ++i) {
        const auto v = (*a)[i].value<std::int64_t>();
        if (!v || *v < 0) {
          throw FieldError("level3.seeds[" + std::to_string(i) + "]",
                           "expected a non-negative integer");
        }
        L.seeds.push_back(static_cast<std::uint64_t>(*v));
      }
    }
    L.footprint_radius_m =
        positive(number(*l3, "level3", "footprint_radius_m", L.footprint_radius_m),
                 "level3.footprint_radius_m");
    L.heading_band_deg = positive(number(*l3, "level3", "heading_band_deg", L.heading_band_deg),
                                  "level3.heading_band_deg");
    L.transient_excursion_m =
        positive(number(*l3, "level3", "transient_excursion_m", L.transient_excursion_m),
                 "level3.transient_excursion_m");
  }

  if (const toml::table* f = optional_table(root, "failures")) {
    only_keys(*f, "failures", {"single_thrusters", "package_groups", "group"});
    s.single_thrusters = flag(*f, "failures", "single_thrusters", true);
    s.package_groups = flag(*f, "failures", "package_groups", true);
    if (const toml::node* g = f->get("group")) {
      const toml::array* a = g->as_array();
      if (a == nullptr) {
        throw FieldError("failures.group", "expected an array of tables");
      }
      for (std::size_t i = 0; i < a->size(); ++i) {
        const std::string gname = "failures.group[" + std::to_string(i) + "]";
        const toml::table* gt = (*a)[i].as_table();
        if (gt == nullptr) {
          throw FieldError(gname, "expected a table");
        }
        only_keys(*gt, gname, {"name", "thrusters", "source"});
        CapabilityStudy::Group grp;
        grp.name = text(*gt, gname, "name");
        (void)text(*gt, gname, "source");  // every group says where it comes from
        const toml::node* th = gt->get("thrusters");
        const toml::array* ta = th == nullptr ? nullptr : th->as_array();
        if (ta == nullptr || ta->empty()) {
          throw FieldError(join(gname, "thrusters"), "expected a non-empty array of thruster ids");
        }
        for (std::size_t k = 0; k < ta->size(); ++k) {
          const auto id = (*ta)[k].value<std::string>();
          if (!id) {
            throw FieldError(join(gname, "thrusters") + "[" + std::to_string(k) + "]",
                             "expected a thruster id (string)");
          }
          grp.thrusters.push_back(*id);
        }
        s.groups.push_back(grp);
      }
    }
  }
  return s;
}

}  // namespace

plant::LoadResult<CapabilityStudy> load_capability_study(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    return plant::io::parse_error(path, e);
  }
  try {
    return parse(root, path);
  } catch (const FieldError& e) {
    return plant::io::load_error(path, root, e);
  }
}

plant::LoadResult<std::vector<FailureCase>> failure_cases(
    const CapabilityStudy& study, const std::vector<std::string>& ids,
    const std::vector<PackageGroup>& package_groups) {
  std::vector<FailureCase> out;
  out.push_back(FailureCase{"intact", {}, {}, false});
  if (study.single_thrusters) {
    for (std::size_t i = 0; i < ids.size(); ++i) {
      FailureCase c{"lost " + ids[i], {}, {ids[i]}, false};
      c.excluded[i] = true;
      out.push_back(c);
    }
  }
  for (const PackageGroup& pg :
       study.package_groups ? package_groups : std::vector<PackageGroup>{}) {
    FailureCase c{pg.name + " lost", {}, pg.thrusters, true};
    for (const std::string& id : pg.thrusters) {
      const auto at = std::find(ids.begin(), ids.end(), id);
      if (at != ids.end()) {
        c.excluded[static_cast<std::size_t>(at - ids.begin())] = true;
      }
    }
    out.push_back(c);
  }
  for (std::size_t g = 0; g < study.groups.size(); ++g) {
    FailureCase c{study.groups[g].name, {}, study.groups[g].thrusters, true};
    for (std::size_t k = 0; k < study.groups[g].thrusters.size(); ++k) {
      const std::string& id = study.groups[g].thrusters[k];
      std::size_t i = 0;
      while (i < ids.size() && ids[i] != id) {
        ++i;
      }
      if (i == ids.size()) {
        const std::string field =
            "failures.group[" + std::to_string(g) + "].thrusters[" + std::to_string(k) + "]";
        return plant::io::refusal_in_file(
            study.file, field, "unknown thruster \"" + id + "\" (not in the vessel's layout)");
      }
      c.excluded[i] = true;
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace dp::capability

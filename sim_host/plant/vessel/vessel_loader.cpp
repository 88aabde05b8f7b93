#include "sim_host/plant/vessel/vessel_loader.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

#include "sim_host/plant/vessel/fluid_memory.hpp"

namespace dp::plant {
namespace {

using io::child_path;
using io::index_path;
using io::Json;

constexpr const char* kFormat = "dp-plant vessel 1";

double sourced_number(const Json& obj, const std::string& key, const std::string& path) {
  return io::as_number(io::sourced(obj, key, path), child_path(child_path(path, key), "value"));
}

Matrix6 sourced_matrix6(const Json& obj, const std::string& key, const std::string& path) {
  return io::as_matrix6(io::sourced(obj, key, path), child_path(child_path(path, key), "value"));
}

std::vector<double> ascending(std::vector<double> v, const std::string& path) {
  if (v.size() < 2) {
    throw FieldError(path, "need at least two values");
  }
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (!(v[i] > v[i - 1])) {
      throw FieldError(index_path(path, i), "values must be ascending");
    }
  }
  return v;
}

// Reads a [6][nf][nh] array into `out` (row-major, same layout as WaveForceTable::index).
void read_table(const Json& j, std::size_t nf, std::size_t nh, const std::string& path,
                std::vector<double>& out) {
  if (!j.is_array() || j.size() != 6) {
    throw FieldError(path, "expected 6 DOF tables");
  }
  out.clear();
  out.reserve(6 * nf * nh);
  for (std::size_t d = 0; d < 6; ++d) {
    const std::string pd = index_path(path, d);
    if (!j[d].is_array() || j[d].size() != nf) {
      throw FieldError(pd, "expected " + std::to_string(nf) + " frequency rows");
    }
    for (std::size_t f = 0; f < nf; ++f) {
      const auto row = io::as_vector(j[d][f], index_path(pd, f));
      if (row.size() != nh) {
        throw FieldError(index_path(pd, f), "expected " + std::to_string(nh) + " headings");
      }
      out.insert(out.end(), row.begin(), row.end());
    }
  }
}

void check_positive_definite(const Matrix6& m, const std::string& path, const std::string& what) {
  const Matrix6 sym = 0.5 * (m + m.transpose());
  const Eigen::SelfAdjointEigenSolver<Matrix6> es(sym);
  if (es.eigenvalues().minCoeff() <= 0.0) {
    std::ostringstream s;
    s << what << " is not positive definite (smallest eigenvalue of its symmetric part "
      << es.eigenvalues().minCoeff() << ")";
    throw FieldError(path, s.str());
  }
}

void check_positive_semidefinite(const Matrix6& m, const std::string& path,
                                 const std::string& what) {
  const Matrix6 sym = 0.5 * (m + m.transpose());
  const Eigen::SelfAdjointEigenSolver<Matrix6> es(sym);
  const double scale = std::max(1.0, sym.cwiseAbs().maxCoeff());
  if (es.eigenvalues().minCoeff() < -1e-9 * scale) {
    std::ostringstream s;
    s << what << " has a negative eigenvalue " << es.eigenvalues().minCoeff()
      << " (it would feed energy into the vessel)";
    throw FieldError(path, s.str());
  }
}

FluidMemoryPair read_memory_pair(const Json& j, const std::string& path) {
  FluidMemoryPair p;
  const int i = io::as_int(io::require(j, "i", path), child_path(path, "i"));
  const int jj = io::as_int(io::require(j, "j", path), child_path(path, "j"));
  if (i < 1 || i > 6) {
    throw FieldError(child_path(path, "i"), "DOF index must be 1..6");
  }
  if (jj < 1 || jj > 6) {
    throw FieldError(child_path(path, "j"), "DOF index must be 1..6");
  }
  p.output_dof = i - 1;
  p.input_dof = jj - 1;
  const std::string pa = child_path(path, "Ar");
  p.a = io::as_matrix(io::require(j, "Ar", path), pa);
  if (p.a.rows() != p.a.cols()) {
    throw FieldError(pa, "Ar must be square");
  }
  const auto n = static_cast<std::size_t>(p.a.rows());
  const auto b = io::as_vector(io::require(j, "Br", path), child_path(path, "Br"));
  const auto c = io::as_vector(io::require(j, "Cr", path), child_path(path, "Cr"));
  if (b.size() != n) {
    throw FieldError(child_path(path, "Br"), "length must equal Ar's size");
  }
  if (c.size() != n) {
    throw FieldError(child_path(path, "Cr"), "length must equal Ar's size");
  }
  p.b = Eigen::Map<const Eigen::VectorXd>(b.data(), static_cast<Eigen::Index>(n));
  p.c = Eigen::Map<const Eigen::VectorXd>(c.data(), static_cast<Eigen::Index>(n));
  p.d = io::number(j, "Dr", path);
  const double abscissa = memory_spectral_abscissa(p);
  if (!(abscissa < 0.0)) {
    std::ostringstream s;
    s << "unstable memory model (" << i << "," << jj << "): Ar has an eigenvalue with real part "
      << abscissa << " >= 0";
    throw FieldError(pa, s.str());
  }
  return p;
}

VesselModel parse(const Json& doc) {
  VesselModel v;
  const std::string format = io::string(doc, "format", "");
  if (format != kFormat) {
    throw FieldError("format", "expected \"" + std::string(kFormat) + "\", got \"" + format + "\"");
  }
  v.name = io::string(doc, "name", "");
  v.length_m = io::require_positive(sourced_number(doc, "length_m", ""), "length_m.value");
  v.beam_m = io::require_positive(sourced_number(doc, "beam_m", ""), "beam_m.value");
  v.draught_m = io::require_positive(sourced_number(doc, "draught_m", ""), "draught_m.value");
  v.water_density_kg_m3 = io::require_positive(sourced_number(doc, "water_density_kg_m3", ""),
                                               "water_density_kg_m3.value");
  v.gravity_m_s2 =
      io::require_positive(sourced_number(doc, "gravity_m_s2", ""), "gravity_m_s2.value");
  v.mass_kg = io::require_positive(sourced_number(doc, "mass_kg", ""), "mass_kg.value");

  v.rigid_body_mass = sourced_matrix6(doc, "rigid_body_mass_MRB", "");
  v.added_mass_infinite = sourced_matrix6(doc, "added_mass_infinite_frequency_Ainf", "");
  v.linear_damping = sourced_matrix6(doc, "linear_damping_D", "");
  v.restoring = sourced_matrix6(doc, "restoring_G", "");
  for (int k = 0; k < 3; ++k) {
    if (std::abs(v.rigid_body_mass(k, k) - v.mass_kg) > 1e-6 * v.mass_kg) {
      throw FieldError("rigid_body_mass_MRB.value",
                       "diagonal translation entries must equal mass_kg");
    }
  }
  check_positive_definite(v.rigid_body_mass, "rigid_body_mass_MRB.value", "M_RB");
  check_positive_definite(v.mass(), "added_mass_infinite_frequency_Ainf.value",
                          "M = M_RB + A(inf)");
  check_positive_semidefinite(v.linear_damping, "linear_damping_D.value", "linear damping D");
  check_positive_semidefinite(v.restoring, "restoring_G.value", "restoring G");

  const Json& qd = io::require(doc, "quadratic_damping", "");
  v.surge_quadratic_damping_kg_m =
      io::require_non_negative(sourced_number(qd, "surge_Xuu_kg_m", "quadratic_damping"),
                               "quadratic_damping.surge_Xuu_kg_m.value");
  v.cross_flow.drag_coefficient = io::require_non_negative(
      sourced_number(qd, "cross_flow_drag_coefficient", "quadratic_damping"),
      "quadratic_damping.cross_flow_drag_coefficient.value");
  v.cross_flow.strips = io::as_int(io::sourced(qd, "cross_flow_strips", "quadratic_damping"),
                                   "quadratic_damping.cross_flow_strips.value");
  if (v.cross_flow.strips < 1) {
    throw FieldError("quadratic_damping.cross_flow_strips.value", "must be at least 1");
  }

  const Json& mem = io::sourced(doc, "fluid_memory", "");
  if (!mem.is_array()) {
    throw FieldError("fluid_memory.value", "expected an array of pairs");
  }
  for (std::size_t k = 0; k < mem.size(); ++k) {
    v.fluid_memory.push_back(read_memory_pair(mem[k], index_path("fluid_memory.value", k)));
  }

  {
    const std::string p = "wave_force_rao";
    const Json& w = io::require(doc, p, "");
    v.wave_force.frequencies_rad_s =
        ascending(io::as_vector(io::sourced(w, "frequencies_rad_s", p), p + ".frequencies_rad_s"),
                  p + ".frequencies_rad_s.value");
    v.wave_force.headings_rad = ascending(
        io::as_vector(io::sourced(w, "headings_rad", p), p + ".headings_rad"), p + ".headings_rad");
    const std::size_t nf = v.wave_force.frequencies_rad_s.size();
    const std::size_t nh = v.wave_force.headings_rad.size();
    std::vector<double> amp, phase;
    read_table(io::sourced(w, "amplitude", p), nf, nh, p + ".amplitude.value", amp);
    read_table(io::sourced(w, "phase_rad", p), nf, nh, p + ".phase_rad.value", phase);
    v.wave_force.re.resize(amp.size());
    v.wave_force.im.resize(amp.size());
    for (std::size_t k = 0; k < amp.size(); ++k) {
      if (amp[k] < 0.0) {
        throw FieldError(p + ".amplitude.value", "negative RAO amplitude");
      }
      v.wave_force.re[k] = amp[k] * std::cos(phase[k]);
      v.wave_force.im[k] = amp[k] * std::sin(phase[k]);
    }
  }
  {
    const std::string p = "wave_drift";
    const Json& w = io::require(doc, p, "");
    v.wave_drift.frequencies_rad_s =
        ascending(io::as_vector(io::sourced(w, "frequencies_rad_s", p), p + ".frequencies_rad_s"),
                  p + ".frequencies_rad_s.value");
    v.wave_drift.headings_rad = ascending(
        io::as_vector(io::sourced(w, "headings_rad", p), p + ".headings_rad"), p + ".headings_rad");
    read_table(io::sourced(w, "coefficients", p), v.wave_drift.frequencies_rad_s.size(),
               v.wave_drift.headings_rad.size(), p + ".coefficients.value",
               v.wave_drift.coefficients);
  }
  {
    const std::string p = "wind";
    const Json& w = io::require(doc, p, "");
    auto pos = [&](const char* key) {
      return io::require_positive(sourced_number(w, key, p), p + "." + key + ".value");
    };
    v.wind.frontal_area_m2 = pos("frontal_area_m2");
    v.wind.lateral_area_m2 = pos("lateral_area_m2");
    v.wind.lateral_centroid_height_m = pos("lateral_centroid_height_m");
    v.wind.lateral_centroid_x_m = sourced_number(w, "lateral_centroid_x_m", p);
    v.wind.length_overall_m = pos("length_overall_m");
    v.wind.air_density_kg_m3 = pos("air_density_kg_m3");
    v.wind.cd_transverse = pos("blendermann_CD_t");
    v.wind.cd_longitudinal_bow = pos("blendermann_CD_l_AF_bow");
    v.wind.cd_longitudinal_stern = pos("blendermann_CD_l_AF_stern");
    v.wind.delta = pos("blendermann_delta");
    v.wind.kappa = pos("blendermann_kappa");
  }
  return v;
}

}  // namespace

LoadResult<VesselModel> parse_vessel(const io::Json& doc, const std::string& file) {
  try {
    VesselModel v = parse(doc);
    v.file = file;
    return v;
  } catch (const FieldError& e) {
    return LoadError{file, e.field(), e.reason()};
  }
}

LoadResult<VesselModel> load_vessel(const std::string& path) {
  io::Json doc;
  try {
    doc = io::parse_json_file(path);
  } catch (const FieldError& e) {
    return LoadError{path, e.field(), e.reason()};
  }
  return parse_vessel(doc, path);
}

}  // namespace dp::plant

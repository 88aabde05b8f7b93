// Fluid-memory realisations (paper eqs. 6, 14): stability, and Cr (jwI - Ar)^-1 Br against the
// ShipX B(w) and A(w) - A(inf) - for the unscaled data set (the reference README's figures) and
// for the Froude-scaled models in the default vessel file, compared with the equally scaled
// ShipX data (w' = w / sqrt(lambda), B' = lambda^(2.5 + t_i + t_j) B, A' = lambda^(3 + t_i + t_j)
// A).
#include <gtest/gtest.h>

#include <cmath>

#include "plant_test_support.hpp"
#include "sim_host/plant/io/json_fields.hpp"
#include "sim_host/plant/vessel/fluid_memory.hpp"

namespace dp::plant {
namespace {

using test::data_path;
using test::default_vessel;

struct Shipx {
  io::Json doc;
  std::vector<FluidMemoryPair> pairs;
};

const Shipx& shipx() {
  static const Shipx s = [] {
    Shipx out;
    out.doc = io::parse_json_file(data_path(test::kShipxFile));
    for (const auto& fm : out.doc["state_space"]["fluid_memory"]) {
      FluidMemoryPair p;
      p.output_dof = fm["i"].get<int>() - 1;
      p.input_dof = fm["j"].get<int>() - 1;
      p.a = io::as_matrix(fm["Ar"], "Ar");
      const auto n = p.a.rows();
      p.b.resize(n);
      p.c.resize(n);
      for (Eigen::Index k = 0; k < n; ++k) {
        const auto& b = fm["Br"][static_cast<std::size_t>(k)];
        const auto& c = fm["Cr"][static_cast<std::size_t>(k)];
        p.b[k] = b.is_array() ? b[0].get<double>() : b.get<double>();
        p.c[k] = c.is_array() ? c[0].get<double>() : c.get<double>();
      }
      const auto& d = fm["Dr"][0];
      p.d = d.is_array() ? d[0].get<double>() : d.get<double>();
      out.pairs.push_back(p);
    }
    return out;
  }();
  return s;
}

const FluidMemoryPair* find_pair(const std::vector<FluidMemoryPair>& pairs, int i, int j) {
  for (const auto& p : pairs) {
    if (p.output_dof == i && p.input_dof == j) return &p;
  }
  return nullptr;
}

double rel_err(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}

TEST(FluidMemory, EveryModelInTheDefaultVesselIsStable) {
  const auto& v = default_vessel();
  EXPECT_EQ(v.fluid_memory.size(), 14u);  // 18 ShipX pairs minus 4 empty placeholders
  for (const auto& p : v.fluid_memory) {
    EXPECT_LT(memory_spectral_abscissa(p), -1e-3)
        << "pair (" << p.output_dof + 1 << "," << p.input_dof + 1 << ")";
  }
}

// The reference README's figures for the unscaled ShipX ship.
TEST(FluidMemory, ShipxSwayAndYawMatchReferenceFigures) {
  const auto* sway = find_pair(shipx().pairs, kSway, kSway);
  const auto* yaw = find_pair(shipx().pairs, kYaw, kYaw);
  ASSERT_NE(sway, nullptr);
  ASSERT_NE(yaw, nullptr);
  const auto ks = memory_frequency_response(*sway, 0.5235988);
  EXPECT_NEAR(ks.real(), 6.67e5, 0.005 * 6.67e5);  // README figures have 3 digits
  EXPECT_NEAR(ks.imag() / 0.5235988, 4.24e6, 0.005 * 4.24e6);
  const auto ky = memory_frequency_response(*yaw, 0.8975979);
  EXPECT_NEAR(ky.real(), 1.09e9, 0.005 * 1.09e9);
  EXPECT_NEAR(ky.imag() / 0.8975979, 9.79e8, 0.005 * 9.79e8);
}

struct Check {
  int i;
  int j;
  double omega_rad_s;  // ShipX frequency
};

// B(w) and A(w) - A(inf) of ShipX at a tabulated frequency.
void shipx_coefficients(int i, int j, double w, double& b, double& a_minus_ainf) {
  const auto& d = shipx().doc;
  const auto& freqs = d["freqs"];
  std::size_t k = 0;
  for (; k < freqs.size(); ++k) {
    if (std::abs(freqs[k].get<double>() - w) < 1e-6) break;
  }
  ASSERT_LT(k, freqs.size()) << "frequency not tabulated";
  const auto si = static_cast<std::size_t>(i), sj = static_cast<std::size_t>(j);
  b = d["B_potential_damping"][si][sj][k].get<double>();
  a_minus_ainf = d["A_added_mass"][si][sj][k].get<double>() -
                 d["state_space"]["MA_infinite_frequency"][si][sj].get<double>();
}

TEST(FluidMemory, ShipxModelsReproduceDampingAndAddedMassWithin5Percent) {
  for (const Check c : {Check{kSway, kSway, 0.5235988}, Check{kYaw, kYaw, 0.8975979}}) {
    double b = 0.0, a = 0.0;
    shipx_coefficients(c.i, c.j, c.omega_rad_s, b, a);
    const auto k = memory_frequency_response(*find_pair(shipx().pairs, c.i, c.j), c.omega_rad_s);
    EXPECT_LT(rel_err(k.real(), b), 0.05) << "B(" << c.i + 1 << "," << c.j + 1 << ")";
    EXPECT_LT(rel_err(k.imag() / c.omega_rad_s, a), 0.05) << "A-Ainf";
  }
}

TEST(FluidMemory, ScaledModelsReproduceScaledDampingAndAddedMassWithin5Percent) {
  const auto& v = default_vessel();
  const double lambda = v.length_m / 82.800003;  // ShipX Lpp
  const int rot[6] = {0, 0, 0, 1, 1, 1};
  for (const Check c : {Check{kSway, kSway, 0.5235988}, Check{kYaw, kYaw, 0.8975979}}) {
    double b = 0.0, a = 0.0;
    shipx_coefficients(c.i, c.j, c.omega_rad_s, b, a);
    const double e = rot[c.i] + rot[c.j];
    const double b_scaled = b * std::pow(lambda, 2.5 + e);
    const double a_scaled = a * std::pow(lambda, 3.0 + e);
    const double w_scaled = c.omega_rad_s / std::sqrt(lambda);
    const auto* pair = find_pair(v.fluid_memory, c.i, c.j);
    ASSERT_NE(pair, nullptr);
    const auto k = memory_frequency_response(*pair, w_scaled);
    EXPECT_LT(rel_err(k.real(), b_scaled), 0.05) << "B'(" << c.i + 1 << "," << c.j + 1 << ")";
    EXPECT_LT(rel_err(k.imag() / w_scaled, a_scaled), 0.05) << "A'-Ainf'";
  }
}

TEST(FluidMemory, StateSpaceEvaluationMatchesPairs) {
  const auto& v = default_vessel();
  const FluidMemory mem(v.fluid_memory);
  std::vector<double> x(static_cast<std::size_t>(mem.state_size()), 0.0);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = 0.01 * static_cast<double>(k + 1);
  Vector6 nu;
  nu << 0.1, 0.2, 0.3, 0.01, 0.02, 0.03;
  Vector6 mu;
  std::vector<double> xd(x.size());
  mem.evaluate(x.data(), nu, mu, xd.data());
  Vector6 expected = Vector6::Zero();
  Eigen::Index off = 0;
  for (const auto& p : v.fluid_memory) {
    const auto n = p.a.rows();
    const Eigen::Map<const Eigen::VectorXd> xs(x.data() + off, n);
    expected[p.output_dof] += p.c.dot(xs) + p.d * nu[p.input_dof];
    const Eigen::VectorXd xdot = p.a * xs + p.b * nu[p.input_dof];
    for (Eigen::Index r = 0; r < n; ++r) {
      EXPECT_NEAR(xd[static_cast<std::size_t>(off + r)], xdot[r], 1e-9);
    }
    off += n;
  }
  EXPECT_LT((mu - expected).norm(), 1e-6 * expected.norm());
}

}  // namespace
}  // namespace dp::plant

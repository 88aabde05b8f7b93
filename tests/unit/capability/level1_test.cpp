// Level 1 capability (sim_host/capability/level1.hpp): the DNV table's interpolation, one
// direction against a hand calculation on a layout whose attainable set is known in closed
// form, and the sanity properties on both vessels' studies: every failure case at most the
// intact capability in every direction, port/starboard symmetry of the symmetric cases.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "sim_host/capability/dp_number_table.hpp"
#include "sim_host/capability/level1.hpp"
#include "sim_host/capability/level1_report.hpp"
#include "sim_host/capability/study_inputs.hpp"
#include "sim_host/plant/environment/mean_loads.hpp"

namespace dp::capability {
namespace {

StudyInputs inputs(const std::string& vessel) {
  auto r = load_study_inputs(std::string(DP_CAPABILITY_STUDY_DIR) + "/" + vessel + ".toml");
  if (!r.ok()) throw std::runtime_error(r.error().message());
  return std::move(r).value();
}

TEST(DpNumberTable, RowsAndInterpolation) {
  EXPECT_DOUBLE_EQ(dp_environment(7).wind_m_s, 17.1);
  EXPECT_DOUBLE_EQ(dp_environment(7).hs_m, 4.2);
  EXPECT_DOUBLE_EQ(dp_environment(11).period_s, 12.0);
  EXPECT_DOUBLE_EQ(dp_environment(20).wind_m_s, 32.6);  // clamped
  const DpEnvironment mid = dp_environment(6.5);
  EXPECT_NEAR(mid.wind_m_s, 0.5 * (13.8 + 17.1), 1e-12);
  EXPECT_NEAR(mid.hs_m, 0.5 * (3.1 + 4.2), 1e-12);
  EXPECT_NEAR(mid.period_s, 0.5 * (8.5 + 9.0), 1e-12);
  EXPECT_DOUBLE_EQ(dp_environment(0.5).period_s, 3.5);  // held below number 1
  EXPECT_NEAR(dp_environment(0.5).current_m_s, 0.125, 1e-12);
}

// Two tunnels at x = +-a (limit T each) and two main propellers on the centreline: for a demand
// (X, Y, N) the tunnels must give t1 + t2 = Y and a (t1 - t2) = N, so the demand is attainable
// exactly when |Y + N/a| <= 2T, |Y - N/a| <= 2T and X is within the mains' range.
TEST(Level1, BeamCapabilityMatchesAHandCalculation) {
  StudyInputs in = inputs("paper_ship_76m");
  allocation::AllocatorConfig& c = in.allocator;
  c.thrusters[1] = c.thrusters[2];  // stern_tunnel_1 (x = -31 m)
  c.thrusters[2] = c.thrusters[5];  // main_port, moved to the centreline
  c.thrusters[3] = c.thrusters[6];  // main_starboard, moved to the centreline
  c.thrusters[2].y_m = 0.0;
  c.thrusters[3].y_m = 0.0;
  c.thruster_count = 4;
  const double a = c.thrusters[0].x_m;
  ASSERT_DOUBLE_EQ(-c.thrusters[1].x_m, a);
  const double t_max = c.thrusters[0].max_thrust_N;
  const double x_max = c.thrusters[2].max_thrust_N + c.thrusters[3].max_thrust_N;
  const double x_min = c.thrusters[2].min_thrust_N + c.thrusters[3].min_thrust_N;
  const Level1Analysis l1(in.hydrodynamics, c, in.study);
  ASSERT_TRUE(l1.ok());
  const FailureCase intact{"intact", {}, {}, false};

  const double dir = 90.0;
  auto hand_ok = [&](double n) {
    const plant::MeanLoads m = l1.loads(n, dir);
    const plant::Vector6 t = m.total();
    const double x = -t[plant::kSurge], y = -t[plant::kSway], nz = -t[plant::kYaw];
    return std::abs(y + nz / a) <= 2 * t_max && std::abs(y - nz / a) <= 2 * t_max && x <= x_max &&
           x >= x_min;
  };
  int hand = 0;
  while (hand < kMaxDpNumber && hand_ok(hand + 1)) ++hand;
  double lo = hand, hi = hand + 1;
  while (hi - lo > 1e-3) ((hand_ok(0.5 * (lo + hi))) ? lo : hi) = 0.5 * (lo + hi);

  const Level1Point p = l1.evaluate(intact, dir);
  EXPECT_EQ(p.dp_number, hand);
  EXPECT_GT(hand, 1);  // a real test: the limit lies inside the table
  EXPECT_LT(hand, kMaxDpNumber);
  EXPECT_NEAR(p.dp_number_continuous, lo, 0.02);
  EXPECT_LE(p.max_utilisation, 1.0 + 1e-9);
  // At the continuous limit a tunnel is at full thrust.
  const allocation::SteadyStateAllocation s =
      l1.best_allocation(l1.demand(p.dp_number_continuous, dir), intact);
  double peak = 0.0;
  for (std::size_t i = 0; i < 2; ++i)
    peak = std::max(peak, std::abs(s.commands[i].thrust_N) / t_max);
  EXPECT_GT(peak, 0.98);
}

void expect_failures_within_intact(const std::string& vessel) {
  const StudyInputs in = inputs(vessel);
  const Level1Analysis l1(in.hydrodynamics, in.allocator, in.study);
  ASSERT_TRUE(l1.ok());
  const Level1Result intact = l1.run(in.cases.front());
  ASSERT_EQ(intact.points.size(), 36U);
  for (std::size_t k = 1; k < in.cases.size(); ++k) {
    const Level1Result r = l1.run(in.cases[k]);
    for (std::size_t d = 0; d < r.points.size(); ++d) {
      EXPECT_LE(r.points[d].dp_number, intact.points[d].dp_number)
          << vessel << " " << r.failure.name << " at " << r.points[d].direction_deg;
      EXPECT_LE(r.points[d].dp_number_continuous, intact.points[d].dp_number_continuous + 0.011)
          << vessel << " " << r.failure.name << " at " << r.points[d].direction_deg;
      EXPECT_TRUE(r.points[d].monotone) << vessel << " " << r.failure.name;
    }
  }
  // Port/starboard: both layouts and hulls are symmetric about the centreline (the bow
  // azimuth's forbidden sector 170-190 deg is too), so the intact polar is.
  for (std::size_t d = 1; d < 18; ++d) {
    const Level1Point& s = intact.points[d];
    const Level1Point& p = intact.points[36 - d];
    EXPECT_EQ(s.dp_number, p.dp_number) << vessel << " at " << s.direction_deg;
    EXPECT_NEAR(s.dp_number_continuous, p.dp_number_continuous, 0.03)
        << vessel << " at " << s.direction_deg;
  }
}

TEST(Level1, PaperShipFailuresNeverExceedIntactAndIntactIsSymmetric) {
  expect_failures_within_intact("paper_ship_76m");
}

TEST(Level1, MssSupplyFailuresNeverExceedIntactAndIntactIsSymmetric) {
  expect_failures_within_intact("mss_supply_82m");
}

// The mirror of a single thruster lost is its mirror image lost at the mirrored direction.
TEST(Level1, MirroredFailuresMirror) {
  const StudyInputs in = inputs("mss_supply_82m");
  const Level1Analysis l1(in.hydrodynamics, in.allocator, in.study);
  const FailureCase* port = nullptr;
  const FailureCase* stbd = nullptr;
  for (const FailureCase& c : in.cases) {
    if (c.name == "lost stern_azimuth_port") port = &c;
    if (c.name == "lost stern_azimuth_starboard") stbd = &c;
  }
  ASSERT_NE(port, nullptr);
  ASSERT_NE(stbd, nullptr);
  for (const double d : {30.0, 60.0, 90.0, 120.0, 150.0}) {
    const Level1Point a = l1.evaluate(*port, d);
    const Level1Point b = l1.evaluate(*stbd, 360.0 - d);
    EXPECT_EQ(a.dp_number, b.dp_number) << d;
    EXPECT_NEAR(a.dp_number_continuous, b.dp_number_continuous, 0.05) << d;
  }
}

// The allocator's steady state with a single exclusion is what the consequence analysis uses.
// Every CSV row has the header's columns, and the columns hold what their names say (a row
// once lacked the within-limits pair, so the plot read utilisations as DP numbers).
TEST(Level1Report, RowsMatchTheirHeader) {
  auto r = load_study_inputs(std::string(DP_CAPABILITY_TEST_DATA_DIR) + "/campaign_small.toml");
  ASSERT_TRUE(r.ok()) << r.error().message();
  const StudyInputs& in = r.value();
  const Level1Analysis l1(in.hydrodynamics, in.allocator, in.study, in.controller_limits);
  std::vector<Level1Result> results;
  for (const FailureCase& c : in.cases) results.push_back(l1.run(c));
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    ("dp_level1_report_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::string error;
  ASSERT_TRUE(write_level1_report(dir.string(), in, l1.criterion(), results, error)) << error;
  auto fields = [](const std::string& line) {
    std::vector<std::string> v(1);
    for (const char ch : line) {
      if (ch == ',') {
        v.emplace_back();
      } else {
        v.back() += ch;
      }
    }
    return v;
  };
  for (const Level1Result& res : results) {
    std::ifstream f(dir / ("level1_" + case_slug(res.failure.name) + ".csv"));
    std::string line;
    ASSERT_TRUE(std::getline(f, line));
    const auto head = fields(line);
    std::size_t rows = 0;
    while (std::getline(f, line)) {
      const auto v = fields(line);
      ASSERT_EQ(v.size(), head.size()) << line;
      const Level1Point& p = res.points[rows++];
      for (std::size_t i = 0; i < head.size(); ++i) {
        if (head[i] == "dp_number") {
          EXPECT_EQ(std::stoi(v[i]), p.dp_number);
        }
        if (head[i] == "dp_number_within_limits") {
          EXPECT_EQ(std::stoi(v[i]), p.dp_number_within_limits);
        }
        if (head[i] == "direction_deg") {
          EXPECT_DOUBLE_EQ(std::stod(v[i]), p.direction_deg);
        }
      }
    }
    EXPECT_EQ(rows, res.points.size());
  }
  std::filesystem::remove_all(dir);
}

TEST(Level1, SteadyStateAgreesWithTheConsequenceResidual) {
  const StudyInputs in = inputs("paper_ship_76m");
  allocation::ThrustAllocator alloc;
  ASSERT_EQ(alloc.init(in.allocator), Status::kOk);
  const Vector3 tau(2.0e5, 4.0e5, -1.5e6);
  for (std::size_t i = 0; i < in.allocator.thruster_count; ++i) {
    std::array<bool, kMaxThrusters> ex{};
    ex[i] = true;
    const allocation::SteadyStateAllocation s = alloc.steady_state(tau, ex);
    EXPECT_DOUBLE_EQ(s.relative_residual, alloc.steady_state_residual(tau, i));
    EXPECT_EQ(s.commands[i].thrust_N, 0.0);
    Vector3 sum = Vector3::Zero();
    for (std::size_t k = 0; k < in.allocator.thruster_count; ++k) {
      sum += alloc.force_of(k, s.commands[k].thrust_N, s.commands[k].direction_rad);
    }
    EXPECT_LT((sum - s.achieved).norm(), 1e-6 * tau.norm());
  }
}

}  // namespace
}  // namespace dp::capability

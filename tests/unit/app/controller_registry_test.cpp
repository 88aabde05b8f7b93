// The built-in controller table (firmware/app/controller_registry.hpp): every row sets up from
// the paper vessel's node config and steps, names and kinds round-trip, names are unique.
// That DpNode runs each row: dp_node_test.cpp (DpNodeTest.RunsEveryRegisteredController).
#include "firmware/app/controller_registry.hpp"
#include "tests/unit/app/test_keys.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <string_view>

#include "firmware/app/dp_node.hpp"
#include "firmware/vessel/default_vessel.hpp"

namespace dp::app {
namespace {

static_assert(kControllerCount >= 1U);
static_assert(std::string_view{to_string(builtin_controller("pid"))} == "pid");
static_assert(builtin_controller("nmpc_paper") == ControllerKind{0},
              "the first row is DpNodeConfig's default");

ControllerKind row(std::size_t i) {
  return static_cast<ControllerKind>(i);
}

struct PaperConfig {
  DpNodeConfig cfg;
  control::ControlModel model;
  PaperConfig() {
    EXPECT_EQ(vessel::default_vessel_node_config(cfg), Status::kOk);
    test::use_test_keys(cfg);
    EXPECT_EQ(model.init(cfg.model_mass, cfg.model_damping), Status::kOk);
  }
};

TEST(ControllerRegistryTest, EveryRowSetsUpFromThePaperConfigAndSteps) {
  const PaperConfig paper;
  const double dt_s = static_cast<double>(paper.cfg.period_ns) * 1e-9;
  for (std::size_t i = 0U; i < kControllerCount; ++i) {
    SCOPED_TRACE(kControllerTable[i].name);
    ControllerSet set;
    control::Controller* c = nullptr;
    ASSERT_EQ(init_controller(row(i), paper.cfg, paper.model, set, c), Status::kOk);
    ASSERT_NE(c, nullptr);
    control::ControllerInput in{};
    in.eta_d = dp::Vector3{10.0, 5.0, 0.1};  // 10 m north, 5 m east, 0.1 rad to go
    in.nu = dp::Vector3{0.2, 0.1, 0.001};    // moving: the PID's first step has no error yet
    control::ControllerOutput out{};
    ASSERT_EQ(c->step(in, dt_s, out), Status::kOk);
    EXPECT_TRUE(out.tau.allFinite());
    EXPECT_GT(out.tau.norm(), 0.0);
    for (Eigen::Index k = 0; k < 3; ++k) {
      EXPECT_LE(std::abs(out.tau(k)), paper.cfg.limits.max_abs(k));
    }
    c->reset();  // restarts what the law keeps between steps; a second step still works
    EXPECT_EQ(c->step(in, dt_s, out), Status::kOk);
  }
}

TEST(ControllerRegistryTest, NamesAndKindsRoundTripAndNamesAreUnique) {
  EXPECT_EQ(DpNodeConfig{}.controller_kind, ControllerKind{0});
  std::set<std::string> names;
  for (std::size_t i = 0U; i < kControllerCount; ++i) {
    const ControllerKind k = row(i);
    EXPECT_TRUE(is_builtin(k));
    EXPECT_STREQ(to_string(k), kControllerTable[i].name);
    ControllerKind back{};
    ASSERT_TRUE(parse_controller_kind(to_string(k), back));
    EXPECT_EQ(back, k);
    EXPECT_TRUE(names.insert(kControllerTable[i].name).second)
        << "duplicate name " << kControllerTable[i].name;
    EXPECT_NE(kControllerTable[i].init, nullptr);
  }
  EXPECT_EQ(names.size(), kControllerCount);
}

TEST(ControllerRegistryTest, UnknownNamesAndKindsAreRefused) {
  ControllerKind k = builtin_controller("pid");
  EXPECT_FALSE(parse_controller_kind("nmpc", k));
  EXPECT_FALSE(parse_controller_kind("", k));
  EXPECT_FALSE(parse_controller_kind("PID", k));
  EXPECT_EQ(k, builtin_controller("pid"));  // unchanged
  const ControllerKind outside = row(kControllerCount);
  EXPECT_FALSE(is_builtin(outside));
  EXPECT_STREQ(to_string(outside), "unknown");
  const PaperConfig paper;
  ControllerSet set;
  control::Controller* c = nullptr;
  EXPECT_EQ(init_controller(outside, paper.cfg, paper.model, set, c), Status::kInvalidArgument);
  EXPECT_EQ(c, nullptr);
}

TEST(ControllerRegistryTest, RefusedParametersLeaveNoController) {
  PaperConfig paper;
  paper.cfg.limits.max_abs.x() = -1.0;  // every law refuses a negative limit
  for (std::size_t i = 0U; i < kControllerCount; ++i) {
    SCOPED_TRACE(kControllerTable[i].name);
    ControllerSet set;
    control::Controller* c = nullptr;
    EXPECT_EQ(init_controller(row(i), paper.cfg, paper.model, set, c), Status::kInvalidArgument);
    EXPECT_EQ(c, nullptr);
  }
}

}  // namespace
}  // namespace dp::app

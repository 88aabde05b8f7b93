// dpfw start-up configuration: the committed defaults file equals the compiled-in settings, which
// hold nothing of a vessel; a site file on top of a vessel package; invalid files are refused with
// a message naming the field.
#include "firmware/programs/dpfw_config.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "firmware/vessel/default_vessel.hpp"

namespace dp::programs {
namespace {

// What dpfw has before it reads a site file: the compiled-in settings and the vessel package.
void with_vessel(DpfwConfig& c) {
  ASSERT_EQ(default_dpfw_config(c), Status::kOk);
  ASSERT_EQ(vessel::default_vessel_node_config(c.node), Status::kOk);
}

Status parse(const std::string& text, DpfwConfig& c, ErrorText& e) {
  with_vessel(c);
  return parse_dpfw_config(text.data(), text.size(), c, e);
}

// Nothing of a vessel is compiled in: without a package the node has no thrusters, no control
// model and no sensor addresses, and DpNode would refuse it.
TEST(DpfwConfigTest, CompiledDefaultsHoldNoVessel) {
  DpfwConfig c;
  ASSERT_EQ(default_dpfw_config(c), Status::kOk);
  EXPECT_EQ(c.node.allocator.thruster_count, 0U);
  EXPECT_EQ(c.node.decoder.sources[app::kGnssDevice][0], app::kNoSource);
  EXPECT_EQ(c.node.model_mass, dp::Matrix3::Identity());
  const char* field = nullptr;
  EXPECT_EQ(app::validate_node_config(c.node, &field), Status::kInvalidArgument);
}

TEST(DpfwConfigTest, CommittedFileEqualsCompiledDefault) {
  DpfwConfig def;
  with_vessel(def);
  DpfwConfig c;
  with_vessel(c);
  ErrorText e{};
  const std::string path = std::string(DP_SOURCE_DIR) + "/firmware/config/dpfw_defaults.json";
  ASSERT_EQ(load_dpfw_config_file(path.c_str(), c, e), Status::kOk) << e.data();
  EXPECT_STREQ(c.sensor_interface.data(), "vcan0");
  EXPECT_STREQ(c.control_interface.data(), "vcan1");
  const app::DpNodeConfig& a = c.node;
  const app::DpNodeConfig& b = def.node;
  EXPECT_EQ(a.period_ns, b.period_ns);
  EXPECT_EQ(a.controller_kind, b.controller_kind);
  EXPECT_EQ(a.nmpc.horizon_s, b.nmpc.horizon_s);
  EXPECT_EQ(a.nmpc.lambda1, b.nmpc.lambda1);
  EXPECT_EQ(a.nmpc.lambda2, b.nmpc.lambda2);
  EXPECT_EQ(a.nmpc.lambda3, b.nmpc.lambda3);
  EXPECT_EQ(a.nmpc.output_weight, b.nmpc.output_weight);
  EXPECT_EQ(a.limits.max_abs, b.limits.max_abs);
  EXPECT_EQ(a.decoder.sources[app::kGnssDevice], b.decoder.sources[app::kGnssDevice]);
  EXPECT_EQ(a.decoder.sources[app::kGyroDevice], b.decoder.sources[app::kGyroDevice]);
  EXPECT_EQ(a.decoder.sources[app::kMruDevice][0], b.decoder.sources[app::kMruDevice][0]);
  EXPECT_EQ(a.decoder.sources[app::kWindDevice][0], b.decoder.sources[app::kWindDevice][0]);
  EXPECT_EQ(a.decoder.e2e_timeout_ns, b.decoder.e2e_timeout_ns);
  EXPECT_EQ(a.setpoint.max_distance_m, b.setpoint.max_distance_m);
  EXPECT_EQ(a.setpoint.raw_step, b.setpoint.raw_step);
  EXPECT_EQ(a.timeouts.operator_heartbeat_ns, b.timeouts.operator_heartbeat_ns);
  EXPECT_EQ(a.timeouts.thruster_feedback_ns, b.timeouts.thruster_feedback_ns);
  EXPECT_EQ(a.allocator.period_s, b.allocator.period_s);
}

TEST(DpfwConfigTest, OverridesAndPeriod) {
  DpfwConfig c;
  ErrorText e{};
  ASSERT_EQ(parse(R"({"controller_kind": {"value": "pid", "source": "x"},
                     "setpoint_raw_step": true, "sensor_interface": "can7",
                     "period_ms": {"value": 50}, "gnss_sources": {"value": [1, 2]}})",
                  c, e),
            Status::kOk)
      << e.data();
  EXPECT_EQ(c.node.controller_kind, app::builtin_controller("pid"));
  EXPECT_TRUE(c.node.setpoint.raw_step);
  EXPECT_STREQ(c.sensor_interface.data(), "can7");
  EXPECT_EQ(c.node.period_ns, 50 * kNsPerMs);
  EXPECT_DOUBLE_EQ(c.node.allocator.period_s, 0.05);
  EXPECT_DOUBLE_EQ(c.node.estimator.observer.period_s, 0.05);
  EXPECT_EQ(c.node.decoder.sources[app::kGnssDevice][1], 2U);
  EXPECT_EQ(c.node.decoder.sources[app::kGnssDevice][2], app::kNoSource);
}

struct Bad {
  const char* text;
  const char* field;
};

// controller_kind takes the controller table's names (firmware/app/controller_registry.hpp), and
// a refusal lists them.
TEST(DpfwConfigTest, ControllerKindNamesComeFromTheTable) {
  for (std::size_t i = 0U; i < app::kControllerCount; ++i) {
    DpfwConfig c;
    ErrorText e{};
    const std::string name = app::kControllerTable[i].name;
    ASSERT_EQ(parse(R"({"controller_kind": ")" + name + "\"}", c, e), Status::kOk) << e.data();
    EXPECT_EQ(c.node.controller_kind, static_cast<app::ControllerKind>(i));
  }
  DpfwConfig c;
  ErrorText e{};
  ASSERT_EQ(parse(R"({"controller_kind": "lqr"})", c, e), Status::kInvalidArgument);
  for (const app::ControllerEntry& row : app::kControllerTable) {
    EXPECT_NE(std::strstr(e.data(), (std::string("\"") + row.name + "\"").c_str()), nullptr)
        << e.data();
  }
}

TEST(DpfwConfigTest, InvalidFilesNameTheField) {
  const Bad cases[] = {
      {R"({"nmpc_T_s": {"value": -9}})", "nmpc_T_s"},
      {R"({"nmpc_lambda2": "small"})", "nmpc_lambda2"},
      {R"({"controller_kind": {"value": "lqr"}})", "controller_kind"},
      {R"({"period_ms": {"value": 0}})", "period_ms"},
      {R"({"gnss_sources": {"value": [10, 300]}})", "gnss_sources"},
      {R"({"setpoint_raw_step": {"value": 1}})", "setpoint_raw_step"},
      {R"({"timeout_wind_s": {"source": "no value"}})", "timeout_wind_s"},
      {R"({"sensor_interface": {"value": "a_much_too_long_name"}})", "sensor_interface"},
      {R"({"nmpc_output_weight": {"value": [1, 1]}})", "nmpc_output_weight"},
      {R"({"typo_field": 1})", "typo_field"},
      {R"({"gyro_sources": {"value": [20, 20, 22]}})", "gyro_sources"},
  };
  for (const Bad& b : cases) {
    DpfwConfig c;
    ErrorText e{};
    EXPECT_EQ(parse(b.text, c, e), Status::kInvalidArgument) << b.text;
    EXPECT_NE(std::strstr(e.data(), b.field), nullptr) << b.text << " -> " << e.data();
  }
  DpfwConfig c;
  ErrorText e{};
  EXPECT_EQ(parse("{ not json", c, e), Status::kInvalidArgument);
  EXPECT_NE(std::strstr(e.data(), "JSON"), nullptr);
  // A syntax error names its line and column.
  EXPECT_EQ(parse("{\n  \"period_ms\": {\"value\": 100},\n  \"nmpc_T_s\" {}\n}", c, e),
            Status::kInvalidArgument);
  EXPECT_NE(std::strstr(e.data(), "at line 3, column 14"), nullptr) << e.data();
  EXPECT_EQ(parse("[1, 2]", c, e), Status::kInvalidArgument);
  EXPECT_EQ(load_dpfw_config_file("/nonexistent/dpfw.json", c, e), Status::kIoError);
}

}  // namespace
}  // namespace dp::programs

namespace dp::programs {
namespace {

// A redundant pair is the site's: redundancy_instance names this dpfw A or B; the defaults are
// a single dpfw and the compiled timeouts; a wrong name or an out-of-range timeout is refused.
TEST(DpfwConfigTest, RedundancyInstanceIsASiteChoice) {
  DpfwConfig c;
  ErrorText e{};
  ASSERT_EQ(parse("{}", c, e), Status::kOk);
  EXPECT_FALSE(c.node.redundancy.enabled);
  EXPECT_EQ(c.node.redundancy.peer_timeout_ns, 400 * kNsPerMs);
  EXPECT_EQ(c.node.redundancy.listen_ns, 1 * kNsPerS);
  EXPECT_TRUE(c.node.redundancy.state_on_sensor_bus);  // the second path, by default
  ASSERT_EQ(parse(R"({"redundancy_state_on_sensor_bus": false})", c, e), Status::kOk) << e.data();
  EXPECT_FALSE(c.node.redundancy.state_on_sensor_bus);
  EXPECT_EQ(parse(R"({"redundancy_state_on_sensor_bus": 1})", c, e), Status::kInvalidArgument);
  EXPECT_NE(std::strstr(e.data(), "redundancy_state_on_sensor_bus"), nullptr) << e.data();
  ASSERT_EQ(parse(R"({"redundancy_instance": {"value": "B", "source": "bridge B"}})", c, e),
            Status::kOk)
      << e.data();
  EXPECT_TRUE(c.node.redundancy.enabled);
  EXPECT_EQ(c.node.redundancy.instance, 1U);
  const char* field = nullptr;
  EXPECT_EQ(app::validate_node_config(c.node, &field), Status::kOk) << field;
  ASSERT_EQ(parse(R"({"redundancy_instance": "A", "redundancy_peer_timeout_s": 0.3})", c, e),
            Status::kOk);
  EXPECT_EQ(c.node.redundancy.instance, 0U);
  EXPECT_EQ(c.node.redundancy.peer_timeout_ns, 300 * kNsPerMs);
  EXPECT_EQ(parse(R"({"redundancy_instance": "C"})", c, e), Status::kInvalidArgument);
  EXPECT_NE(std::strstr(e.data(), "redundancy_instance"), nullptr) << e.data();
  // 0.95 s leaves no period of the 1 s takeover: refused, naming the part.
  EXPECT_EQ(parse(R"({"redundancy_instance": "A", "redundancy_peer_timeout_s": 0.95})", c, e),
            Status::kInvalidArgument);
  EXPECT_NE(std::strstr(e.data(), "redundancy"), nullptr) << e.data();
}

}  // namespace
}  // namespace dp::programs

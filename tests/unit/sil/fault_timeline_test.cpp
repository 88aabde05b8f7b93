// The fault timeline loader (every refusal names the field and the reason) and the injector
// (what each fault does to the samples and the thrusters), on the failure-mode base scenario's
// plant (sim_host/scenarios/faults/hold_c2_fault.toml).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sim_host/faults/fault_injector.hpp"
#include "sim_host/faults/fault_timeline.hpp"
#include "sim_host/sil/sil_scenario.hpp"

namespace dp::faults {
namespace {

const std::string kHeader = "format = \"dp-fault-timeline-1\"\n";

FaultTimeline parse_ok(const std::string& body) {
  auto r = parse_fault_timeline(kHeader + body, "t.toml");
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message());
  return r.ok() ? r.value() : FaultTimeline{};
}

// The refusal's field, a piece of its reason and, where given, its line.
void refused(const std::string& text, const std::string& field, const std::string& reason,
             std::size_t line = 0) {
  auto r = parse_fault_timeline(text, "t.toml");
  ASSERT_FALSE(r.ok()) << text;
  EXPECT_EQ(r.error().field, field) << r.error().message();
  EXPECT_NE(r.error().reason.find(reason), std::string::npos) << r.error().message();
  EXPECT_EQ(r.error().file, "t.toml");
  if (line > 0) {
    EXPECT_EQ(r.error().line, line) << r.error().message();
    EXPECT_EQ(r.error().message().rfind("t.toml:" + std::to_string(line) + ": ", 0), 0U)
        << r.error().message();
  }
}

TEST(FaultTimeline, ReadsEveryKindWithUnitsAndDefaults) {
  const FaultTimeline tl = parse_ok(R"(
[[fault]]
unit = "gnss2"
kind = "offset"
start_s = 10
duration_s = 5.5
north_m = 3.0
[[fault]]
unit = "gnss_all"
kind = "dropout"
start_s = 20.0
[[fault]]
unit = "gyro1"
kind = "drift"
start_s = 0.0
heading_deg_per_s = 0.1
[[fault]]
unit = "wind"
kind = "spike"
start_s = 1.0
speed_m_s = 30.0
[[fault]]
unit = "rot"
kind = "noise"
start_s = 1.0
factor = 10
[[fault]]
unit = "thruster:bow_tunnel_1"
kind = "trip"
start_s = 300.0
)");
  ASSERT_EQ(tl.faults.size(), 6U);
  EXPECT_EQ(tl.faults[0].unit.kind, UnitKind::kGnss);
  EXPECT_EQ(tl.faults[0].unit.index, 1U);
  EXPECT_EQ(tl.faults[0].value[0], 3.0);
  EXPECT_EQ(tl.faults[0].end_s(), 15.5);
  EXPECT_EQ(tl.faults[1].unit.index, Unit::kAll);
  EXPECT_TRUE(std::isinf(tl.faults[1].duration_s));  // stays until the end
  EXPECT_EQ(tl.faults[2].kind, FaultKind::kDrift);
  EXPECT_EQ(tl.faults[2].value[0], 0.1);
  EXPECT_EQ(tl.faults[3].duration_s, 0.0);  // a spike is one sample
  EXPECT_EQ(tl.faults[4].noise_factor, 10.0);
  EXPECT_EQ(tl.faults[5].unit.thruster_id, "bow_tunnel_1");
  EXPECT_EQ(tl.faults[5].label, "fault[5] thruster:bow_tunnel_1 trip");
  EXPECT_TRUE(parse_ok("").empty());  // no [[fault]]: a fault-free run, stated explicitly
}

TEST(FaultTimeline, RefusesBadFilesWithFieldAndReason) {
  const std::string f = "[[fault]]\nunit = \"gnss1\"\nkind = \"freeze\"\nstart_s = 1.0\n";
  refused("format = \"x\"\n", "format", "dp-fault-timeline-1");
  refused(kHeader + "faults = 1\n", "faults", "unknown field", 2);
  refused(kHeader + "[[fault]]\nunit = \"gnss4\"\nkind = \"freeze\"\nstart_s = 1.0\n",
          "fault[0].unit", "unknown unit \"gnss4\"", 3);
  refused(kHeader + "[[fault]]\nunit = \"gnss1\"\nkind = \"melt\"\nstart_s = 1.0\n",
          "fault[0].kind", "unknown kind");
  refused(kHeader + "[[fault]]\nunit = \"gnss1\"\nkind = \"trip\"\nstart_s = 1.0\n",
          "fault[0].kind", "does not apply to a sensor");
  refused(kHeader + "[[fault]]\nunit = \"thruster:x\"\nkind = \"freeze\"\nstart_s = 1.0\n",
          "fault[0].kind", "does not apply to a thruster");
  // A missing key: the line of the table it belongs in.
  refused(kHeader + "[[fault]]\nunit = \"gnss1\"\nkind = \"freeze\"\n", "fault[0].start_s",
          "missing field", 2);
  refused(kHeader + "[[fault]]\nunit = \"gnss1\"\nkind = \"freeze\"\nstart_s = -1.0\n",
          "fault[0].start_s", "must not be negative", 5);
  refused(kHeader + f + "duration_s = 0\n", "fault[0].duration_s", "must be positive");
  refused(kHeader + f + "north_m = 1\n", "fault[0].north_m", "unknown field for gnss1 freeze");
  refused(kHeader + "[[fault]]\nunit = \"gyro1\"\nkind = \"offset\"\nstart_s = 1.0\n", "fault[0]",
          "offset needs a non-zero heading_deg");
  refused(
      kHeader + "[[fault]]\nunit = \"gyro1\"\nkind = \"drift\"\nstart_s = 1.0\nheading_deg = 1\n",
      "fault[0].heading_deg", "unknown field");
  refused(kHeader +
              "[[fault]]\nunit = \"wind\"\nkind = \"spike\"\nstart_s = 1.0\n"
              "duration_s = 2\nspeed_m_s = 3\n",
          "fault[0].duration_s", "one sample");
  refused(kHeader + "[[fault]]\nunit = \"gnss1\"\nkind = \"noise\"\nstart_s = 1.0\nfactor = 1\n",
          "fault[0].factor", "must be > 1");
  refused(kHeader + "[[fault]]\nunit = \"gnss1\"\nkind = \"freeze\"\nstart_s = \"x\"\n",
          "fault[0].start_s", "expected a number");
  refused(
      kHeader + "[[fault]]\nunit = \"thruster:a\"\nkind = \"stuck\"\nstart_s = 1\nratio = 1.5\n",
      "fault[0].ratio", "-1..1");
  refused(
      kHeader + "[[fault]]\nunit = \"thruster:a\"\nkind = \"drive_off\"\nstart_s = 1\nratio = 1\n",
      "fault[0].ratio", "unknown field for thruster:a drive_off");
  refused(kHeader + "[[fault]]\nunit = \"gnss1\"\nkind = \"feedback_frozen\"\nstart_s = 1\n",
          "fault[0].kind", "does not apply to a sensor");
  auto bad = parse_fault_timeline(kHeader + "[[fault]\n", "t.toml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().reason.find("TOML parse error at line 2"), std::string::npos)
      << bad.error().message();
  auto missing = load_fault_timeline("/nonexistent/timeline.toml");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().file, "/nonexistent/timeline.toml");
}

// Bus faults (HIL only): their parameters, and the refusals of bad ones.
TEST(FaultTimeline, ReadsBusFaults) {
  const FaultTimeline tl = parse_ok(
      "[[fault]]\nunit = \"sensor_bus\"\nkind = \"frame_loss\"\nstart_s = 10\nduration_s = 5\n"
      "percent = 30\n"
      "[[fault]]\nunit = \"control_bus\"\nkind = \"frame_delay\"\nstart_s = 20\n"
      "duration_s = 5\ndelay_ms = 50\njitter_ms = 20\n"
      "[[fault]]\nunit = \"sensor_bus\"\nkind = \"frame_corrupt\"\nstart_s = 30\n"
      "duration_s = 5\npercent = 1.5\n"
      "[[fault]]\nunit = \"control_bus\"\nkind = \"interface_down\"\nstart_s = 40\n"
      "duration_s = 5\n"
      "[[fault]]\nunit = \"control_bus\"\nkind = \"babbler\"\nstart_s = 50\nduration_s = 5\n"
      "id = \"0x001\"\nrate_hz = 2000\n"
      "[[fault]]\nunit = \"sensor_bus\"\nkind = \"babbler\"\nstart_s = 60\nduration_s = 5\n"
      "id = \"0x09F80210\"\nrate_hz = 100\n");
  ASSERT_EQ(tl.faults.size(), 6U);
  EXPECT_EQ(tl.faults[0].unit.kind, UnitKind::kSensorBus);
  EXPECT_EQ(tl.faults[0].label, "fault[0] sensor_bus frame_loss");
  EXPECT_DOUBLE_EQ(tl.faults[0].bus.percent, 30.0);
  EXPECT_DOUBLE_EQ(tl.faults[1].bus.delay_ms, 50.0);
  EXPECT_DOUBLE_EQ(tl.faults[1].bus.jitter_ms, 20.0);
  EXPECT_DOUBLE_EQ(tl.faults[2].bus.percent, 1.5);
  EXPECT_EQ(tl.faults[3].kind, FaultKind::kInterfaceDown);
  EXPECT_EQ(tl.faults[4].bus.id, 0x001U);
  EXPECT_FALSE(tl.faults[4].bus.extended);
  EXPECT_DOUBLE_EQ(tl.faults[4].bus.rate_hz, 2000.0);
  EXPECT_EQ(tl.faults[5].bus.id, 0x09F80210U);
  EXPECT_TRUE(tl.faults[5].bus.extended);
  for (const Fault& f : tl.faults) {
    EXPECT_TRUE(is_bus_fault(f.kind));
    EXPECT_TRUE(is_bus(f.unit.kind));
    EXPECT_FALSE(is_thruster_fault(f.kind));
  }
}

TEST(FaultTimeline, RefusesBadBusFaults) {
  auto bus = [](const std::string& unit, const std::string& kind, const std::string& rest) {
    return kHeader + "[[fault]]\nunit = \"" + unit + "\"\nkind = \"" + kind + "\"\nstart_s = 1\n" +
           rest;
  };
  refused(bus("sensor_bus", "freeze", ""), "fault[0].kind", "does not apply to a bus");
  refused(bus("gnss1", "frame_loss", "percent = 5\n"), "fault[0].kind",
          "does not apply to a sensor");
  refused(bus("sensor_bus", "frame_loss", ""), "fault[0].percent", "missing field");
  refused(bus("sensor_bus", "frame_loss", "percent = 0\n"), "fault[0].percent", "(0, 100]");
  refused(bus("sensor_bus", "frame_corrupt", "percent = 101\n"), "fault[0].percent", "(0, 100]");
  refused(bus("sensor_bus", "frame_loss", "percent = 5\ndelay_ms = 3\n"), "fault[0].delay_ms",
          "unknown field for sensor_bus frame_loss");
  refused(bus("control_bus", "frame_delay", "delay_ms = 10\njitter_ms = 20\n"),
          "fault[0].jitter_ms", "[0, delay_ms]");
  refused(bus("control_bus", "babbler", "id = \"0x800\"\nrate_hz = 10\n"), "fault[0].id",
          "11 bits");
  refused(bus("control_bus", "babbler", "id = \"12\"\nrate_hz = 10\n"), "fault[0].id",
          "expected 0x and 3 hex digits");
  refused(bus("control_bus", "babbler", "id = \"0x2000000A\"\nrate_hz = 10\n"), "fault[0].id",
          "29 bits");
  refused(bus("control_bus", "babbler", "id = \"0x001\"\nrate_hz = 0.5\n"), "fault[0].rate_hz",
          "[1, 10000]");
  refused(bus("control_bus", "babbler", "rate_hz = 10\n"), "fault[0].id", "missing field");
  refused(bus("control_bus", "bus_off", "duration_s = 5\n"), "fault[0].passive_s", "missing field");
  refused(bus("control_bus", "bus_off", "passive_s = 0.2\n"), "fault[0].duration_s",
          "driver's restart");
  refused(bus("control_bus", "bus_off", "duration_s = 5\npassive_s = 6\n"), "fault[0].passive_s",
          "[0, duration_s]");
  refused(bus("control_bus", "bus_off", "duration_s = 5\npassive_s = 1\ninstance = \"C\"\n"),
          "fault[0].instance", "expected \"A\" or \"B\"");
  refused(bus("control_bus", "bus_off", "duration_s = 5\npassive_s = 1\npercent = 3\n"),
          "fault[0].percent", "unknown field for control_bus bus_off");
}

// dpfw's own CAN controller: error passive, then bus-off until the restart (issue 13).
TEST(FaultTimeline, ReadsABusOffAndRefusesTwoAtOnceOnABus) {
  const FaultTimeline tl = parse_ok(
      "[[fault]]\nunit = \"control_bus\"\nkind = \"bus_off\"\nstart_s = 10\nduration_s = 5\n"
      "passive_s = 0.2\n"
      "[[fault]]\nunit = \"sensor_bus\"\nkind = \"bus_off\"\nstart_s = 12\nduration_s = 5\n"
      "passive_s = 5\ninstance = \"B\"\n");
  ASSERT_EQ(tl.faults.size(), 2U);
  EXPECT_EQ(tl.faults[0].kind, FaultKind::kBusOff);
  EXPECT_TRUE(is_bus_fault(FaultKind::kBusOff));
  EXPECT_DOUBLE_EQ(tl.faults[0].bus.passive_s, 0.2);
  EXPECT_DOUBLE_EQ(tl.faults[1].bus.passive_s, 5.0);
  EXPECT_EQ(tl.faults[0].bus.instance, 0U);  // A (dpfw alone) unless it says
  EXPECT_EQ(tl.faults[1].bus.instance, 1U);
  EXPECT_EQ(bus_faults_clash(tl, 1.0), "");  // one per bus
  FaultTimeline two = tl;
  two.faults[1].unit.kind = UnitKind::kControlBus;
  two.faults[1].bus.instance = 1U;  // B's controller: its own
  EXPECT_EQ(bus_faults_clash(two, 1.0), "");
  two.faults[1].bus.instance = 0U;
  EXPECT_NE(bus_faults_clash(two, 1.0).find("one bus-off of a controller at a time"),
            std::string::npos);
}

// Issue 14: a GNSS receiver that states a worse fix method (PGN 129029).
TEST(FaultTimeline, FixDegradedIsForGnssWithAKnownMethod) {
  auto fault = [](const std::string& unit, const std::string& rest) {
    return kHeader + "[[fault]]\nunit = \"" + unit + "\"\nkind = \"fix_degraded\"\nstart_s = 1\n" +
           rest;
  };
  refused(fault("gyro1", "method = \"gnss_fix\"\n"), "fault[0].kind", "applies to a GNSS receiver");
  refused(fault("gnss1", ""), "fault[0].method", "missing field");
  refused(fault("gnss1", "method = \"autonomous\"\n"), "fault[0].method", "unknown method");
  refused(fault("gnss1", "method = \"gnss_fix\"\nfactor = 2\n"), "fault[0].factor",
          "unknown field for gnss1 fix_degraded");
  auto ok = parse_fault_timeline(fault("gnss2", "method = \"dead_reckoning\"\nduration_s = 5\n"),
                                 "t.toml");
  ASSERT_TRUE(ok.ok()) << ok.error().message();
  EXPECT_EQ(ok.value().faults[0].fix_method, 6U);
}

// Issue 13 (frame age): one GNSS receiver's frames reach the bus late.
TEST(FaultTimeline, LatencyIsForOneGnssReceiverWithADelay) {
  auto fault = [](const std::string& unit, const std::string& rest) {
    return kHeader + "[[fault]]\nunit = \"" + unit + "\"\nkind = \"latency\"\nstart_s = 1\n" + rest;
  };
  refused(fault("gyro1", "delay_s = 2\n"), "fault[0].kind", "one GNSS receiver");
  refused(fault("gnss_all", "delay_s = 2\n"), "fault[0].kind", "one GNSS receiver");
  refused(fault("gnss1", ""), "fault[0].delay_s", "missing field");
  refused(fault("gnss1", "delay_s = 0\n"), "fault[0].delay_s", "(0, 10]");
  refused(fault("gnss1", "delay_s = 11\n"), "fault[0].delay_s", "(0, 10]");
  refused(fault("gnss1", "delay_s = 2\nfactor = 2\n"), "fault[0].factor", "unknown field");
  auto ok = parse_fault_timeline(fault("gnss3", "delay_s = 1.5\nduration_s = 5\n"), "t.toml");
  ASSERT_TRUE(ok.ok()) << ok.error().message();
  EXPECT_DOUBLE_EQ(ok.value().faults[0].delay_s, 1.5);
}

// Issue 14: a sensor's device that claims another address, or loses its own to another device.
TEST(FaultTimeline, AddressFaultsAreForOneSensorDeviceWithAnAddress) {
  auto fault = [](const std::string& unit, const std::string& kind, const std::string& rest) {
    return kHeader + "[[fault]]\nunit = \"" + unit + "\"\nkind = \"" + kind + "\"\nstart_s = 1\n" +
           rest;
  };
  refused(fault("gnss1", "address_change", ""), "fault[0].address", "missing field");
  refused(fault("gnss1", "address_taken", "address = 254\n"), "fault[0].address", "0..253");
  refused(fault("gnss1", "address_taken", "address = 1.5\n"), "fault[0].address", "0..253");
  refused(fault("rot", "address_change", "address = 50\n"), "fault[0].kind",
          "rot moves with gyro1");
  refused(fault("gnss_all", "address_change", "address = 50\n"), "fault[0].kind",
          "one sensor device");
  refused(fault("thruster:bow_tunnel_1", "address_change", "address = 50\n"), "fault[0].kind",
          "does not apply to a thruster");
  refused(fault("gyro2", "address_change", "address = 50\nfactor = 2\n"), "fault[0].factor",
          "unknown field for gyro2 address_change");
  auto ok = parse_fault_timeline(fault("wind", "address_taken", "address = 140\n"), "t.toml");
  ASSERT_TRUE(ok.ok()) << ok.error().message();
  EXPECT_EQ(ok.value().faults[0].kind, FaultKind::kAddressTaken);
  EXPECT_EQ(ok.value().faults[0].address, 140U);
}

// dp-sim acts out bus faults on its memory buses (sim_host/sil/bus_fault_channel.hpp): a
// scenario takes a timeline with one, and refuses the timelines the HIL's injector refuses (two
// faults on one bus that overlap where one interface cannot hold both), naming them.
plant::LoadResult<sil::SilScenario> scenario_with_timeline(const std::string& name,
                                                           const std::string& faults) {
  const std::string dir = ::testing::TempDir() + "/bus_fault_sil_" + name;
  std::filesystem::create_directories(dir);
  {
    std::ofstream t(dir + "/t.toml");
    t << kHeader << faults;
    std::ifstream base(std::string(DP_SIL_SCENARIO_DIR) + "/faults/hold_c2_fault.toml");
    std::stringstream text;
    text << base.rdbuf();
    std::ofstream sc(dir + "/s.toml");
    std::string body = text.str();
    // The base scenario's paths are relative to its folder: made absolute here.
    const std::string folder = std::string(DP_SIL_SCENARIO_DIR) + "/faults/";
    for (const char* key : {"scenario = \"", "vessel = \""}) {
      for (std::size_t at = body.find(key); at != std::string::npos; at = body.find(key, at + 1U)) {
        body.insert(at + std::strlen(key), folder);
      }
    }
    sc << body << "\n[faults]\nfile = \"" << dir << "/t.toml\"\n";
  }
  return sil::load_sil_scenario(dir + "/s.toml");
}

TEST(FaultTimeline, SilTakesBusFaultsAndRefusesTheOnesThatClash) {
  const std::string down =
      "[[fault]]\nunit = \"control_bus\"\nkind = \"interface_down\"\nstart_s = 10\n"
      "duration_s = 5\n";
  auto one = scenario_with_timeline("one", down);
  ASSERT_TRUE(one.ok()) << one.error().message();
  EXPECT_EQ(one.value().faults.faults.size(), 1U);
  auto two = scenario_with_timeline(
      "two", down +
                 "[[fault]]\nunit = \"control_bus\"\nkind = \"frame_loss\"\nstart_s = 12\n"
                 "duration_s = 5\npercent = 10\n");
  ASSERT_FALSE(two.ok());
  EXPECT_NE(two.error().message().find("fault[1] control_bus frame_loss: overlaps fault[0] "
                                       "control_bus interface_down on the same bus"),
            std::string::npos)
      << two.error().message();
  // The same two on different buses do not clash.
  auto apart = scenario_with_timeline(
      "apart", down +
                   "[[fault]]\nunit = \"sensor_bus\"\nkind = \"frame_loss\"\nstart_s = 12\n"
                   "duration_s = 5\npercent = 10\n");
  EXPECT_TRUE(apart.ok()) << apart.error().message();
}

class Injector : public ::testing::Test {
 protected:
  void SetUp() override {
    auto sc =
        sil::load_sil_scenario(std::string(DP_SIL_SCENARIO_DIR) + "/faults/hold_c2_fault.toml");
    ASSERT_TRUE(sc.ok()) << sc.error().message();
    scenario_ = sc.value().plant.plant;
  }
  plant::PlantConfig scenario_{};
};

TEST_F(Injector, RefusesUnitsThePlantLacks) {
  const plant::Plant pl(scenario_);
  EXPECT_THROW(FaultInjector(parse_ok("[[fault]]\nunit = \"thruster:nope\"\nkind = \"trip\"\n"
                                      "start_s = 1.0\n"),
                             pl),
               std::invalid_argument);
  try {
    (void)FaultInjector(parse_ok("[[fault]]\nunit = \"thruster:nope\"\nkind = \"trip\"\n"
                                 "start_s = 1.0\n"),
                        pl);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bow_tunnel_1"), std::string::npos) << e.what();
  }
  // An azimuth fault on a unit without an azimuth.
  try {
    (void)FaultInjector(parse_ok("[[fault]]\nunit = \"thruster:bow_tunnel_1\"\n"
                                 "kind = \"azimuth_stuck\"\nstart_s = 1.0\n"),
                        pl);
    ADD_FAILURE() << "azimuth_stuck on a tunnel accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not an azimuth thruster"), std::string::npos) << e.what();
  }
  // A sensor index the plant does not have (it has at most 3 of each kind).
  const auto& sensors = pl.config().sensors;
  std::string unit;
  if (sensors.gyro.size() < 3U) unit = "gyro" + std::to_string(sensors.gyro.size() + 1U);
  if (sensors.mru.size() < 3U) unit = "mru" + std::to_string(sensors.mru.size() + 1U);
  if (sensors.gnss.size() < 3U) unit = "gnss" + std::to_string(sensors.gnss.size() + 1U);
  ASSERT_FALSE(unit.empty()) << "the test needs a sensor index the plant lacks";
  EXPECT_THROW(
      FaultInjector(
          parse_ok("[[fault]]\nunit = \"" + unit + "\"\nkind = \"freeze\"\nstart_s = 1.0\n"), pl),
      std::invalid_argument);
}

TEST_F(Injector, AltersSamplesAsEachKindSays) {
  const plant::Plant pl(scenario_);
  FaultInjector inj(parse_ok(R"(
[[fault]]
unit = "gnss1"
kind = "offset"
start_s = 10.0
duration_s = 10.0
north_m = 10.0
[[fault]]
unit = "gyro1"
kind = "freeze"
start_s = 10.0
duration_s = 10.0
[[fault]]
unit = "mru1"
kind = "spike"
start_s = 10.0
roll_deg = 20.0
[[fault]]
unit = "wind"
kind = "drift"
start_s = 10.0
speed_m_s_per_s = 0.5
[[fault]]
unit = "rot"
kind = "dropout"
start_s = 10.0
duration_s = 1.0
)"),
                    pl);
  auto step = [&](double t, double heading) {
    plant::SensorSamples s;
    s.gnss.push_back({t, 0, 60.0, 2.5});
    s.gyro.push_back({t, 0, heading});
    s.mru.push_back({t, 0, 0.01, 0.0});
    s.anemometer.push_back({t, 5.0, 1.0});
    s.rate_of_turn.push_back({t, 0.001});
    inj.apply_sensors(s);
    return s;
  };
  plant::SensorSamples s = step(9.0, 0.5);  // before: untouched
  EXPECT_EQ(s.gnss[0].latitude_deg, 60.0);
  EXPECT_EQ(s.gyro[0].heading_rad, 0.5);
  s = step(10.0, 0.7);
  // 10 m north at 60 deg N: the WGS-84 meridian radius there is about 6.384e6 m.
  EXPECT_NEAR((s.gnss[0].latitude_deg - 60.0) * M_PI / 180.0 * 6.384e6, 10.0, 0.02);
  EXPECT_EQ(s.gnss[0].longitude_deg, 2.5);
  EXPECT_EQ(s.gyro[0].heading_rad, 0.5);  // frozen at the last value before the fault
  EXPECT_NEAR(s.mru[0].roll_rad, 0.01 + 20.0 * M_PI / 180.0, 1e-12);
  EXPECT_EQ(s.anemometer[0].apparent_speed_m_s, 5.0);  // the drift starts from zero
  EXPECT_TRUE(inj.dropped(UnitKind::kRateOfTurn, 0U, 10.0));
  s = step(12.0, 0.9);
  EXPECT_EQ(s.mru[0].roll_rad, 0.01);  // one sample only
  EXPECT_NEAR(s.anemometer[0].apparent_speed_m_s, 6.0, 1e-12);
  EXPECT_FALSE(inj.dropped(UnitKind::kRateOfTurn, 0U, 12.0));
  s = step(20.0, 1.1);  // offset and freeze cleared
  EXPECT_EQ(s.gnss[0].latitude_deg, 60.0);
  EXPECT_EQ(s.gyro[0].heading_rad, 1.1);
  // Events: every fault started; the cleared ones said so, the spike on its sample.
  int starts = 0, clears = 0;
  for (const FaultEvent& e : inj.events()) (e.started ? starts : clears)++;
  EXPECT_EQ(starts, 5);
  EXPECT_EQ(clears, 4);  // offset, freeze, spike, dropout (the drift stays)
  EXPECT_GT(inj.counters().samples_altered, 0U);
}

TEST_F(Injector, SetsAndClearsThrusterFaults) {
  plant::Plant pl(scenario_);
  FaultInjector inj(parse_ok("[[fault]]\nunit = \"thruster:main_port\"\nkind = \"stuck\"\n"
                             "start_s = 5.0\nduration_s = 5.0\n"),
                    pl);
  std::size_t k = 0;
  while (pl.thruster(k).spec().id != "main_port") ++k;
  inj.apply_thrusters(4.9, pl);
  EXPECT_EQ(pl.thruster(k).fault(), plant::ThrusterFault::kNone);
  inj.apply_thrusters(5.0, pl);
  EXPECT_EQ(pl.thruster(k).fault(), plant::ThrusterFault::kStuck);
  inj.apply_thrusters(10.0, pl);
  EXPECT_EQ(pl.thruster(k).fault(), plant::ThrusterFault::kNone);
  EXPECT_EQ(inj.events().size(), 2U);
  EXPECT_EQ(inj.counters().thruster_fault_changes, 2U);
}

TEST_F(Injector, MapsEverySilentThrusterKindAndTheStuckRatio) {
  plant::Plant pl(scenario_);
  FaultInjector inj(
      parse_ok("[[fault]]\nunit = \"thruster:bow_tunnel_1\"\nkind = \"stuck\"\nstart_s = 1.0\n"
               "ratio = 0.5\n"
               "[[fault]]\nunit = \"thruster:bow_tunnel_2\"\nkind = \"drive_off\"\nstart_s = 1.0\n"
               "[[fault]]\nunit = \"thruster:bow_azimuth\"\nkind = \"azimuth_stuck\"\n"
               "start_s = 1.0\n"
               "[[fault]]\nunit = \"thruster:main_port\"\nkind = \"feedback_frozen\"\n"
               "start_s = 1.0\n"),
      pl);
  auto index = [&](const char* id) {
    std::size_t k = 0;
    while (pl.thruster(k).spec().id != id) ++k;
    return k;
  };
  inj.apply_thrusters(1.0, pl);
  EXPECT_EQ(pl.thruster(index("bow_tunnel_1")).fault(), plant::ThrusterFault::kStuck);
  EXPECT_EQ(pl.thruster(index("bow_tunnel_2")).fault(), plant::ThrusterFault::kDriveOff);
  EXPECT_EQ(pl.thruster(index("bow_azimuth")).fault(), plant::ThrusterFault::kAzimuthStuck);
  EXPECT_EQ(pl.thruster(index("main_port")).fault(), plant::ThrusterFault::kFeedbackFrozen);
  // stuck at 0.5 of the rated forward thrust: the unit runs there.
  for (int i = 0; i < 600; ++i) ASSERT_TRUE(pl.step(0.05).ok);
  const plant::Thruster& t = pl.thruster(index("bow_tunnel_1"));
  EXPECT_NEAR(t.thrust_N(), 0.5 * t.spec().max_forward_thrust_N, 1.0);
}

}  // namespace
}  // namespace dp::faults

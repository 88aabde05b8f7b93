// PlantNode over in-memory buses with a manual clock: every PGN at its sensor's rate and
// decodable by the firmware's FrameDecoder to the plant's values within the DBC resolution,
// thruster commands applied, E2E-invalid commands rejected and counted, the drive timeout ramp,
// feedback decodable, "not available" on dropout, and the log formats.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <regex>
#include <string>

#include <unistd.h>

#include "firmware/app/frame_decoder.hpp"
#include "firmware/app/frame_encoder.hpp"
#include "firmware/math/angles.hpp"
#include "firmware/protocol/message_spec.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "hal/can/memory_bus.hpp"
#include "hal/time/manual_clock.hpp"
#include "sim_host/can_node/node_log.hpp"
#include "sim_host/can_node/plant_node.hpp"
#include "sim_host/plant/scenario/scenario.hpp"
#include "tests/unit/app/test_keys.hpp"

namespace {

using dp::kNsPerMs;
using dp::kNsPerS;
using dp::Status;
using dp::TimeNs;
using dp::protocol::Bus;
using dp::sim::PlantNode;
using dp::sim::PlantNodeConfig;

using Segment = dp::hal::MemoryBusSegment<4, 512>;
using Node = Segment::Node;

constexpr TimeNs kStepNs = 50 * kNsPerMs;  // the plant step (20 Hz)

dp::plant::Scenario load(const char* name) {
  auto r = dp::plant::load_scenario(std::string(DP_PLANT_DATA_DIR) + "/scenarios/" + name);
  if (!r) {
    ADD_FAILURE() << r.error().message();
    std::abort();
  }
  return std::move(r).value();
}

dp::app::DecoderConfig decoder_config_for(const PlantNodeConfig& c, std::size_t thrusters) {
  dp::app::DecoderConfig d{};
  d.sources[dp::app::kGnssDevice] = c.gnss_sources;
  d.sources[dp::app::kGyroDevice] = c.gyro_sources;
  d.sources[dp::app::kMruDevice][0] = c.mru_sources[0];
  d.sources[dp::app::kWindDevice][0] = c.wind_source;
  for (std::size_t k = 0U; k < c.names.size(); ++k) {
    d.names[k] = c.names[k];
  }
  d.thruster_count = thrusters;
  return d;
}

// The firmware's side of both buses: a decoder, an encoder, and what they saw.
struct Firmware {
  Node sensor;
  Node control;
  dp::app::FrameDecoder decoder;
  dp::app::FrameEncoder encoder;
  dp::app::Inputs inputs;
  std::vector<dp::hal::CanRxFrame> sensor_frames;
  std::vector<dp::hal::CanRxFrame> control_frames;
  std::size_t decode_failures{0};

  void drain(TimeNs now) {
    dp::hal::CanRxFrame rx;
    while (sensor.receive(rx) == Status::kOk) {
      sensor_frames.push_back(rx);
      if (decoder.decode(rx, Bus::kSensor, inputs) != Status::kOk) ++decode_failures;
    }
    while (control.receive(rx) == Status::kOk) {
      control_frames.push_back(rx);
      if (decoder.decode(rx, Bus::kControl, inputs) != Status::kOk) ++decode_failures;
    }
    decoder.poll(now);
  }
  dp::security::AuthSigner signer = [] {
    dp::security::AuthSigner s;
    EXPECT_EQ(s.init(dp::test::test_dpfw_key()), Status::kOk);
    return s;
  }();
  /// Sends a frame and its authenticator, as dpfw does (issue 16).
  Status send_signed(const dp::hal::CanFrame& f, TimeNs deadline) {
    dp::hal::CanFrame auth{};
    if (signer.sign(f, deadline, auth) != Status::kOk) return Status::kInvalidArgument;
    const Status st = control.send(f, deadline);
    return st == Status::kOk ? control.send(auth, deadline) : st;
  }
  void command(std::size_t k, bool enable, double ratio, double azimuth, TimeNs now) {
    dp::hal::CanFrame f;
    ASSERT_EQ(encoder.thruster_command(k, {enable, ratio, azimuth}, f), Status::kOk);
    ASSERT_EQ(send_signed(f, now + 100 * kNsPerMs), Status::kOk);
  }
};

class PlantNodeTest : public ::testing::Test {
 protected:
  void SetUp() override { make("paper_condition2_calm.toml", PlantNodeConfig{}); }

  void make(const char* scenario, PlantNodeConfig cfg) {
    cfg.dpfw_key = dp::test::test_dpfw_key();
    sc = load(scenario);
    plant = std::make_unique<dp::plant::Plant>(sc.plant);
    sensor_seg = std::make_unique<Segment>();
    control_seg = std::make_unique<Segment>();
    fw = std::make_unique<Firmware>();
    ASSERT_EQ(sensor_seg->attach(plant_sensor), Status::kOk);
    ASSERT_EQ(sensor_seg->attach(fw->sensor), Status::kOk);
    ASSERT_EQ(control_seg->attach(plant_control), Status::kOk);
    ASSERT_EQ(control_seg->attach(fw->control), Status::kOk);
    node = std::make_unique<PlantNode>(*plant, cfg, plant_sensor, plant_control);
    ASSERT_EQ(fw->decoder.init(decoder_config_for(cfg, plant->thruster_count())), Status::kOk);
  }

  // One tick: firmware frames reach the plant, the plant advances, its frames reach the
  // firmware.
  void tick() {
    control_seg->deliver(clock.now_ns());
    node->advance_to(clock.now_ns());
    sensor_seg->deliver(clock.now_ns());
    control_seg->deliver(clock.now_ns());
    fw->drain(clock.now_ns());
    ASSERT_EQ(clock.advance(kStepNs), Status::kOk);
  }

  double rated(std::size_t k) const { return plant->thruster(k).spec().max_forward_thrust_N; }

  dp::plant::Scenario sc;
  std::unique_ptr<dp::plant::Plant> plant;
  dp::hal::ManualClock clock{0};
  Node plant_sensor;
  Node plant_control;
  std::unique_ptr<Segment> sensor_seg;
  std::unique_ptr<Segment> control_seg;
  std::unique_ptr<Firmware> fw;
  std::unique_ptr<PlantNode> node;
};

TEST(PlantNodeConfigTest, DefaultAddressesAreTheFirmwareDecoders) {
  const dp::app::DecoderConfig& d = dp::sim::paper_decoder_config();
  const PlantNodeConfig c{};
  EXPECT_EQ(c.gnss_sources, d.sources[dp::app::kGnssDevice]);
  EXPECT_EQ(c.gyro_sources, d.sources[dp::app::kGyroDevice]);
  EXPECT_EQ(c.mru_sources[0], d.sources[dp::app::kMruDevice][0]);
  EXPECT_EQ(c.wind_source, d.sources[dp::app::kWindDevice][0]);
  EXPECT_EQ(c.rate_of_turn_source, d.sources[dp::app::kGyroDevice][0]);
  EXPECT_NE(d.sources[dp::app::kGnssDevice][0], dp::app::kNoSource);
  const PlantNodeConfig from = dp::sim::plant_node_config_for(d);
  EXPECT_EQ(from.gnss_sources, c.gnss_sources);
  EXPECT_NE(dp::sim::validate(c).find("dpfw_key"), std::string::npos);  // no key: refused
  PlantNodeConfig keyed = c;
  keyed.dpfw_key = dp::test::test_dpfw_key();
  EXPECT_TRUE(dp::sim::validate(keyed).empty());
}

// The plant publishes what the firmware's sensor registry decodes: one publisher per PGN.
TEST(PlantNodeConfigTest, EveryRegisteredSensorPgnHasAPublisher) {
  for (const dp::app::SensorMessage& m : dp::app::builtin_sensor_registry().messages) {
    EXPECT_TRUE(dp::sim::PlantNode::has_publisher(m.pgn)) << "PGN " << m.pgn;
  }
  EXPECT_FALSE(dp::sim::PlantNode::has_publisher(65359U));
}

TEST(PlantNodeConfigTest, ValidateNamesTheField) {
  PlantNodeConfig c{};
  c.gnss_sources = {5, 5, dp::app::kNoSource};
  EXPECT_NE(dp::sim::validate(c).find("gnss_sources"), std::string::npos);
  c = PlantNodeConfig{};
  c.command_timeout_s = 0.0;
  EXPECT_NE(dp::sim::validate(c).find("command_timeout_s"), std::string::npos);
  c = PlantNodeConfig{};
  c.feedback_period_ns = 0;
  EXPECT_NE(dp::sim::validate(c).find("feedback_period_ns"), std::string::npos);
}

TEST_F(PlantNodeTest, EveryPgnAtItsSensorRateAndDecodableToThePlantValues) {
  const double duration_s = 10.0;
  std::map<std::pair<std::uint32_t, std::uint8_t>, int> frames;  // (pgn, source) -> count
  std::size_t checked = 0;
  const auto n_ticks = static_cast<int>(duration_s * 1e9 / static_cast<double>(kStepNs));
  for (int i = 0; i <= n_ticks; ++i) {
    const std::size_t before = fw->sensor_frames.size();
    tick();
    // Each published sample is one frame of this tick (the bus delivers in arbitration order):
    // find it by PGN and source address.
    const auto& pub = node->published_samples();
    // PGN 129029 (issue 14) goes out beside the samples: 7 frames per receiver once a second.
    // Address claims (PGN 60928, issue 14): every named device once, at the first tick.
    std::size_t quality_frames = 0;
    for (std::size_t q = before; q < fw->sensor_frames.size(); ++q) {
      const auto qid = dp::protocol::parse_nmea2000_id(fw->sensor_frames[q].frame.id);
      if (qid.pgn == dp::protocol::kPgnGnssPositionData ||
          qid.pgn == dp::protocol::kPgnIsoAddressClaim) {
        ++quality_frames;
        ++frames[{qid.pgn, qid.source}];
      }
    }
    ASSERT_EQ(fw->sensor_frames.size() - before - quality_frames, pub.size());
    for (std::size_t j = 0; j < pub.size(); ++j) {
      static constexpr std::uint32_t kPgnOf[] = {
          dp::protocol::kPgnPositionRapid, dp::protocol::kPgnVesselHeading,
          dp::protocol::kPgnRateOfTurn, dp::protocol::kPgnAttitude, dp::protocol::kPgnWindData};
      const std::uint32_t want_pgn = kPgnOf[static_cast<std::size_t>(pub[j].kind)];
      const dp::hal::CanRxFrame* found = nullptr;
      for (std::size_t q = before; q < fw->sensor_frames.size(); ++q) {
        const auto qid = dp::protocol::parse_nmea2000_id(fw->sensor_frames[q].frame.id);
        if (qid.pgn == want_pgn && qid.source == pub[j].source) {
          EXPECT_EQ(found, nullptr) << "two frames of one sensor in a tick";
          found = &fw->sensor_frames[q];
        }
      }
      ASSERT_NE(found, nullptr) << to_string(pub[j].kind) << " " << pub[j].index;
      const dp::hal::CanRxFrame& rx = *found;
      const auto id = dp::protocol::parse_nmea2000_id(rx.frame.id);
      EXPECT_TRUE(rx.frame.extended);
      EXPECT_EQ(rx.frame.dlc, 8);
      ++frames[{id.pgn, id.source}];
      const auto& in = fw->inputs;
      const std::size_t k = pub[j].index;
      switch (pub[j].kind) {
        case dp::faults::UnitKind::kGnss:
          EXPECT_EQ(id.pgn, dp::protocol::kPgnPositionRapid);
          EXPECT_EQ(id.priority, 2);
          EXPECT_EQ(in.position[k].received_ns, rx.timestamp_ns);
          EXPECT_NEAR(in.position[k].value.latitude_deg, pub[j].a, 0.5e-7 + 1e-12);
          EXPECT_NEAR(in.position[k].value.longitude_deg, pub[j].b, 0.5e-7 + 1e-12);
          break;
        case dp::faults::UnitKind::kGyro:
          EXPECT_EQ(id.pgn, dp::protocol::kPgnVesselHeading);
          EXPECT_EQ(in.heading[k].received_ns, rx.timestamp_ns);
          EXPECT_FALSE(in.heading[k].value.magnetic);
          EXPECT_NEAR(in.heading[k].value.heading_rad, pub[j].a, 0.5e-4 + 1e-12);
          break;
        case dp::faults::UnitKind::kRateOfTurn:
          EXPECT_EQ(id.pgn, dp::protocol::kPgnRateOfTurn);
          EXPECT_NEAR(in.rate_of_turn[0].value.rate_rad_s, pub[j].a, 0.5 * 3.125e-8 + 1e-15);
          break;
        case dp::faults::UnitKind::kMru:
          EXPECT_EQ(id.pgn, dp::protocol::kPgnAttitude);
          EXPECT_EQ(id.priority, 3);
          EXPECT_NEAR(in.attitude.value.roll_rad, pub[j].a, 0.5e-4 + 1e-12);
          EXPECT_NEAR(in.attitude.value.pitch_rad, pub[j].b, 0.5e-4 + 1e-12);
          break;
        case dp::faults::UnitKind::kWind:
          EXPECT_EQ(id.pgn, dp::protocol::kPgnWindData);
          EXPECT_EQ(in.wind.value.reference, dp::app::WindReference::kApparent);
          EXPECT_NEAR(in.wind.value.speed_m_s, pub[j].a, 0.5e-2 + 1e-12);
          EXPECT_NEAR(in.wind.value.angle_rad, pub[j].b, 0.5e-4 + 1e-12);
          break;
        case dp::faults::UnitKind::kThruster:
        case dp::faults::UnitKind::kSensorBus:
        case dp::faults::UnitKind::kControlBus:
          ADD_FAILURE() << "a published sample of a thruster or a bus";
          break;
      }
      ++checked;
    }
  }
  // Every sensor frame decoded; on the control bus only the first feedback frame of each drive
  // (its E2E sequence start) is not used.
  const auto& dc = fw->decoder.counters();
  EXPECT_EQ(fw->decode_failures, plant->thruster_count())
      << "unknown source " << dc.unknown_source.value() << " na " << dc.not_available.value()
      << " error " << dc.field_error.value() << " range " << dc.out_of_range.value();
  EXPECT_EQ(dc.e2e_not_yet_valid.value(), plant->thruster_count());
  EXPECT_EQ(fw->decoder.counters().not_available.value(), 0U);
  EXPECT_GT(checked, 0U);

  // Rates: each sensor publishes rate x duration frames (+-1), each under its own address.
  const auto& sens = plant->config().sensors;
  const PlantNodeConfig& cfg = node->config();
  auto expect_rate = [&](std::uint32_t pgn, std::uint8_t src, double rate_hz, const char* what) {
    const int n = frames[{pgn, src}];
    EXPECT_NEAR(n, rate_hz * duration_s, 1.0) << what << " source " << int{src};
  };
  for (std::size_t k = 0; k < sens.gnss.size(); ++k) {
    expect_rate(dp::protocol::kPgnPositionRapid, cfg.gnss_sources[k], sens.gnss[k].rate_hz, "gnss");
    // PGN 129029: 7 frames once a second, reassembled and decoded by the firmware's decoder:
    // the receiver's DGNSS fix as configured.
    expect_rate(dp::protocol::kPgnGnssPositionData, cfg.gnss_sources[k], 7.0, "gnss quality");
    ASSERT_TRUE(fw->inputs.gnss_quality[k].ever()) << "gnss " << k;
    EXPECT_EQ(fw->inputs.gnss_quality[k].value.method, cfg.gnss_method);
    EXPECT_NEAR(fw->inputs.gnss_quality[k].value.hdop, cfg.gnss_hdop, 1e-9);
    EXPECT_EQ(fw->inputs.gnss_quality[k].value.satellites, cfg.gnss_satellites);
  }
  EXPECT_EQ(fw->decoder.counters().gnss_quality.value(), sens.gnss.size() * 10U);
  // Each named device claimed its address once (no one asked again), and the firmware's
  // address book took every claim as its own unit's: no move, no conflict.
  std::size_t named = 0U;
  for (const auto& row : cfg.names) {
    for (const dp::protocol::IsoName n : row) {
      named += n != 0U ? 1U : 0U;
    }
  }
  EXPECT_EQ(named, 8U);  // 3 GNSS, 3 gyros, MRU, anemometer
  EXPECT_EQ(node->counters().claims_sent.value(), named);
  const auto& book = fw->decoder.address_book();
  EXPECT_EQ(book.counters().claims.value(), named);
  EXPECT_EQ(book.counters().moves.value(), 0U);
  EXPECT_EQ(book.counters().other_devices.value(), 0U);
  EXPECT_EQ(book.conflicts(), 0U);
  EXPECT_EQ(fw->decoder.fast_packets().counters().completed.value(), sens.gnss.size() * 10U);
  for (std::size_t k = 0; k < sens.gyro.size(); ++k) {
    expect_rate(dp::protocol::kPgnVesselHeading, cfg.gyro_sources[k], sens.gyro[k].rate_hz, "gyro");
  }
  ASSERT_TRUE(sens.rate_of_turn.present);
  expect_rate(dp::protocol::kPgnRateOfTurn, cfg.rate_of_turn_source, sens.rate_of_turn.rate_hz,
              "rate of turn");
  ASSERT_FALSE(sens.mru.empty());
  expect_rate(dp::protocol::kPgnAttitude, cfg.mru_sources[0], sens.mru[0].rate_hz, "mru");
  ASSERT_TRUE(sens.anemometer.present);
  expect_rate(dp::protocol::kPgnWindData, cfg.wind_source, sens.anemometer.rate_hz, "wind");
  EXPECT_GE(sens.gyro[0].rate_hz, 10.0);
  EXPECT_EQ(node->counters().encode_failures.value(), 0U);
  EXPECT_EQ(node->counters().send_failures.value(), 0U);
}

TEST_F(PlantNodeTest, SensorDropoutIsSentAsNotAvailable) {
  // A dropout fault (what dp-plant-node --dropout adds): gnss1 and gyro2 for the first 2.5 s.
  auto tl = dp::faults::parse_fault_timeline(
      "format = \"dp-fault-timeline-1\"\n"
      "[[fault]]\nunit = \"gnss1\"\nkind = \"dropout\"\nstart_s = 0.0\nduration_s = 2.5\n"
      "[[fault]]\nunit = \"gyro2\"\nkind = \"dropout\"\nstart_s = 0.0\nduration_s = 2.5\n",
      "dropouts");
  ASSERT_TRUE(tl.ok()) << tl.error().message();
  node->set_faults(tl.value());
  for (int i = 0; i < 41; ++i) tick();  // 2 s
  EXPECT_FALSE(fw->inputs.position[0].ever());
  EXPECT_TRUE(fw->inputs.position[1].ever());
  EXPECT_FALSE(fw->inputs.heading[1].ever());
  EXPECT_TRUE(fw->inputs.heading[0].ever());
  EXPECT_GT(fw->decoder.counters().not_available.value(), 0U);
  EXPECT_EQ(node->counters().na_frames.value(), fw->decoder.counters().not_available.value());
  for (int i = 0; i < 41; ++i) tick();
  EXPECT_TRUE(fw->inputs.position[0].ever());
  EXPECT_TRUE(fw->inputs.heading[1].ever());
}

TEST_F(PlantNodeTest, DropoutOfASensorThePlantLacksIsRefused) {
  dp::faults::FaultTimeline tl{};
  dp::faults::Fault f{};
  f.unit.kind = dp::faults::UnitKind::kGnss;
  f.unit.index = 7;
  f.kind = dp::faults::FaultKind::kDropout;
  tl.faults.push_back(f);
  EXPECT_THROW(node->set_faults(tl), std::invalid_argument);
}

TEST_F(PlantNodeTest, ThrusterCommandsAreAppliedAsRatioOfRatedThrust) {
  const std::size_t n = plant->thruster_count();
  ASSERT_GT(n, 0U);
  for (int i = 0; i < 3; ++i) {
    for (std::size_t k = 0; k < n; ++k) {
      fw->command(k, true, 0.5 - 0.1 * static_cast<double>(k), 0.25 * static_cast<double>(k),
                  clock.now_ns());
    }
    tick();
  }
  for (std::size_t k = 0; k < n; ++k) {
    const auto& d = node->drive(k);
    const double ratio = 0.5 - 0.1 * static_cast<double>(k);
    EXPECT_TRUE(d.command_fresh) << k;
    EXPECT_NEAR(d.demand_ratio, ratio, 1e-4) << k;
    EXPECT_NEAR(d.demand_N, ratio * rated(k), 1e-4 * rated(k)) << k;
    EXPECT_NEAR(d.azimuth_rad, 0.25 * static_cast<double>(k), 1e-4) << k;
  }
  // The first frame of each source only starts its E2E sequence (sync_frames = 2).
  EXPECT_EQ(node->counters().e2e_not_yet_valid.value(), n);
  EXPECT_EQ(node->counters().commands_accepted.value(), 2 * n);
  EXPECT_EQ(node->counters().e2e_rejected.value(), 0U);
  // The plant's thrusters follow (lag + rate limit): keep commanding for 20 s.
  for (int i = 0; i < 400; ++i) {
    for (std::size_t k = 0; k < n; ++k) {
      fw->command(k, true, 0.5 - 0.1 * static_cast<double>(k), 0.25 * static_cast<double>(k),
                  clock.now_ns());
    }
    tick();
  }
  for (std::size_t k = 0; k < n; ++k) {
    const double want = std::clamp((0.5 - 0.1 * static_cast<double>(k)) * rated(k),
                                   -plant->thruster(k).spec().max_reverse_thrust_N, rated(k));
    EXPECT_NEAR(plant->thruster(k).thrust_N(), want, 0.02 * rated(k)) << k;
  }
  EXPECT_EQ(node->counters().command_timeouts.value(), 0U);
  EXPECT_GT(plant->truth().tau_thrusters_N.head<2>().norm(), 0.0);
}

// The control bus as two segments (HIL's cut between drives, issue 13): a drive of the far
// segment takes its commands from there only and sends its feedback and heartbeat there; a
// command for it on the other segment is counted, not acted on.
TEST_F(PlantNodeTest, AFarSegmentsDriveListensAndTalksOnItsOwnSegmentOnly) {
  const std::size_t n = plant->thruster_count();
  ASSERT_GE(n, 2U);
  Segment far_seg;
  Node plant_far, fw_far;
  ASSERT_EQ(far_seg.attach(plant_far), Status::kOk);
  ASSERT_EQ(far_seg.attach(fw_far), Status::kOk);
  node->set_far_segment(&plant_far, 0b10U);  // drive 1
  auto far_tick = [&] {
    far_seg.deliver(clock.now_ns());
    tick();
    far_seg.deliver(clock.now_ns());
  };
  for (int i = 0; i < 3; ++i) {
    for (std::size_t k = 0; k < n; ++k) {
      fw->command(k, true, 0.3, 0.0, clock.now_ns());  // all on the near segment
    }
    far_tick();
  }
  EXPECT_TRUE(node->drive(0).command_fresh);
  EXPECT_FALSE(node->drive(1).command_fresh);
  EXPECT_EQ(node->counters().other_segment_commands.value(), 3U * 2U);  // command + authenticator
  // Drive 1's feedback and heartbeat only on the far segment.
  const auto on_near = [&](std::uint32_t id) {
    return std::any_of(fw->control_frames.begin(), fw->control_frames.end(),
                       [&](const dp::hal::CanRxFrame& r) { return r.frame.id == id; });
  };
  EXPECT_TRUE(on_near(dp::protocol::kIdThrusterFeedbackBase + 0U));
  EXPECT_FALSE(on_near(dp::protocol::kIdThrusterFeedbackBase + 1U));
  EXPECT_FALSE(on_near(dp::protocol::kIdHeartbeatBase + dp::protocol::kNodeThrusterBase + 1U));
  std::size_t far_feedback = 0U;
  dp::hal::CanRxFrame rx;
  while (fw_far.receive(rx) == Status::kOk) {
    far_feedback += rx.frame.id == dp::protocol::kIdThrusterFeedbackBase + 1U ? 1U : 0U;
  }
  EXPECT_GT(far_feedback, 0U);
  // Its commands on its own segment act.
  for (int i = 0; i < 3; ++i) {
    dp::hal::CanFrame f, auth;
    ASSERT_EQ(fw->encoder.thruster_command(1U, {true, 0.3, 0.0}, f), Status::kOk);
    const TimeNs deadline = clock.now_ns() + 100 * kNsPerMs;
    ASSERT_EQ(fw->signer.sign(f, deadline, auth), Status::kOk);
    ASSERT_EQ(fw_far.send(f, deadline), Status::kOk);
    ASSERT_EQ(fw_far.send(auth, deadline), Status::kOk);
    far_tick();
  }
  EXPECT_TRUE(node->drive(1).command_fresh);
  EXPECT_NEAR(node->drive(1).demand_ratio, 0.3, 1e-4);
  EXPECT_GT(node->counters().far_rx_frames.value(), 0U);
}

TEST_F(PlantNodeTest, E2eInvalidCommandsAreRejectedAndCounted) {
  // Synchronise thruster 0 at 0.4.
  for (int i = 0; i < 3; ++i) {
    fw->command(0, true, 0.4, 0.0, clock.now_ns());
    tick();
  }
  ASSERT_NEAR(node->drive(0).demand_ratio, 0.4, 1e-4);
  const auto before = node->counters().e2e_rejected.value();

  // Corrupted CRC.
  dp::hal::CanFrame f;
  ASSERT_EQ(fw->encoder.thruster_command(0, {true, 0.9, 0.0}, f), Status::kOk);
  f.data[0] ^= 0x5A;
  ASSERT_EQ(fw->send_signed(f, clock.now_ns() + kNsPerS), Status::kOk);
  tick();
  EXPECT_EQ(node->counters().e2e_rejected.value(), before + 1);
  EXPECT_NEAR(node->drive(0).demand_ratio, 0.4, 1e-4);

  // A valid frame of thruster 0 copied to thruster 1's identifier fails the CRC (data ID).
  dp::app::FrameEncoder other;
  ASSERT_EQ(other.thruster_command(0, {true, 0.9, 0.0}, f), Status::kOk);
  f.id = dp::protocol::kIdThrusterCommandBase + 1U;
  ASSERT_EQ(fw->send_signed(f, clock.now_ns() + kNsPerS), Status::kOk);
  tick();
  EXPECT_EQ(node->counters().e2e_rejected.value(), before + 2);
  EXPECT_FALSE(node->drive(1).command_ever);

  // A repeated frame (same alive counter) is not fresh.
  ASSERT_EQ(fw->encoder.thruster_command(0, {true, 0.7, 0.0}, f), Status::kOk);
  ASSERT_EQ(fw->send_signed(f, clock.now_ns() + kNsPerS), Status::kOk);
  ASSERT_EQ(fw->send_signed(f, clock.now_ns() + kNsPerS), Status::kOk);
  tick();
  EXPECT_EQ(node->counters().e2e_rejected.value(), before + 3);
  EXPECT_EQ(node->command_e2e(0).counters().repeated.value(), 1U);
  EXPECT_GE(node->command_e2e(0).counters().crc_errors.value(), 1U);

  // Wrong length and an unknown thruster index.
  dp::hal::CanFrame short_frame = f;
  short_frame.dlc = 4;
  ASSERT_EQ(fw->send_signed(short_frame, clock.now_ns() + kNsPerS), Status::kOk);
  if (plant->thruster_count() < dp::kMaxThrusters) {
    ASSERT_EQ(fw->encoder.thruster_command(7, {true, 0.1, 0.0}, f), Status::kOk);
    ASSERT_EQ(fw->send_signed(f, clock.now_ns() + kNsPerS), Status::kOk);
  }
  // A frame nobody defined.
  dp::hal::CanFrame unknown{};
  unknown.id = 0x555;
  unknown.dlc = 2;
  ASSERT_EQ(fw->control.send(unknown, clock.now_ns() + kNsPerS), Status::kOk);
  tick();
  EXPECT_EQ(node->counters().wrong_length.value(), 1U);
  EXPECT_EQ(node->counters().unknown_id.value(), 1U);
  if (plant->thruster_count() < dp::kMaxThrusters) {
    EXPECT_EQ(node->counters().unexpected_thruster.value(), 1U);
  }
  // Every rejected command is in the log of received commands, marked not accepted.
  EXPECT_NEAR(node->drive(0).commanded_ratio, 0.7, 1e-4);
}

TEST_F(PlantNodeTest, CommandTimeoutRampsTheDriveToZero) {
  const PlantNodeConfig& cfg = node->config();
  ASSERT_DOUBLE_EQ(cfg.command_timeout_s, 0.5);
  for (int i = 0; i < 10; ++i) {
    fw->command(0, true, 0.8, 0.0, clock.now_ns());
    fw->command(1, true, -0.6, 0.0, clock.now_ns());
    tick();
  }
  ASSERT_NEAR(node->drive(0).demand_ratio, 0.8, 1e-4);
  const TimeNs last_cmd = node->drive(0).last_command_ns;
  // Commands stop. Within the timeout the drive holds its demand.
  while (clock.now_ns() <= last_cmd + 500 * kNsPerMs) {
    tick();
    EXPECT_NEAR(node->drive(0).demand_ratio, 0.8, 1e-4);
  }
  tick();
  EXPECT_FALSE(node->drive(0).command_fresh);
  EXPECT_LT(node->drive(0).demand_ratio, 0.8);
  EXPECT_EQ(node->counters().command_timeouts.value(), 2U);
  // It ramps at ramp_down_ratio_per_s (0.5/s): 0.8 takes 1.6 s, -0.6 takes 1.2 s.
  for (int i = 0; i < 10; ++i) tick();  // 0.5 s later
  EXPECT_NEAR(node->drive(0).demand_ratio, 0.8 - cfg.ramp_down_ratio_per_s * 0.55, 0.03);
  EXPECT_NEAR(node->drive(1).demand_ratio, -0.6 + cfg.ramp_down_ratio_per_s * 0.55, 0.03);
  for (int i = 0; i < 30; ++i) tick();
  EXPECT_EQ(node->drive(0).demand_ratio, 0.0);
  EXPECT_EQ(node->drive(1).demand_ratio, 0.0);
  EXPECT_EQ(node->drive(0).demand_N, 0.0);

  // enable = 0 ramps down at once, without waiting for the timeout.
  for (int i = 0; i < 10; ++i) {
    fw->command(2, true, 0.5, 0.0, clock.now_ns());
    tick();
  }
  ASSERT_NEAR(node->drive(2).demand_ratio, 0.5, 1e-4);
  fw->command(2, false, 0.5, 0.0, clock.now_ns());
  tick();
  EXPECT_TRUE(node->drive(2).command_fresh);
  EXPECT_NEAR(node->drive(2).demand_ratio, 0.5 - cfg.ramp_down_ratio_per_s * 0.05, 1e-6);

  // An E2E source that goes invalid (sequence jump) is treated like silence: after the
  // timeout since the last good command, the drive ramps.
  for (int i = 0; i < 10; ++i) {
    fw->command(3, true, 0.3, 0.0, clock.now_ns());
    tick();
  }
  ASSERT_NEAR(node->drive(3).demand_ratio, 0.3, 1e-4);
  dp::hal::CanFrame f;
  for (int j = 0; j < 5; ++j) {
    ASSERT_EQ(fw->encoder.thruster_command(3, {true, 0.3, 0.0}, f), Status::kOk);  // lost
  }
  ASSERT_EQ(fw->encoder.thruster_command(3, {true, 0.9, 0.0}, f), Status::kOk);
  ASSERT_EQ(fw->send_signed(f, clock.now_ns() + kNsPerS), Status::kOk);
  tick();
  EXPECT_FALSE(node->command_e2e(3).valid());
  EXPECT_EQ(node->command_e2e(3).counters().wrong_sequence.value(), 1U);
  EXPECT_FALSE(node->drive(3).command_fresh);
  EXPECT_LT(node->drive(3).demand_ratio, 0.3);
}

// The drives verify dpfw's commands as a real drive would (issue 16): a command without its
// authenticator, or signed with another key, is counted and not acted on.
TEST_F(PlantNodeTest, UnauthenticatedCommandsAreNotActedOn) {
  for (int i = 0; i < 5; ++i) {
    fw->command(0, true, 0.4, 0.0, clock.now_ns());
    tick();
  }
  ASSERT_NEAR(node->drive(0).commanded_ratio, 0.4, 1e-4);
  const auto accepted = node->counters().commands_accepted.value();
  dp::security::AuthSigner rogue;
  dp::security::AuthKey other = dp::test::test_dpfw_key();
  other[0] ^= 1U;
  ASSERT_EQ(rogue.init(other), Status::kOk);
  for (int i = 0; i < 10; ++i) {
    dp::hal::CanFrame f;
    ASSERT_EQ(fw->encoder.thruster_command(0, {true, 1.0, 1.0}, f), Status::kOk);
    ASSERT_EQ(fw->control.send(f, clock.now_ns() + kNsPerS), Status::kOk);  // no authenticator
    ASSERT_EQ(fw->encoder.thruster_command(0, {true, 1.0, 1.0}, f), Status::kOk);
    dp::hal::CanFrame a{};
    ASSERT_EQ(rogue.sign(f, clock.now_ns(), a), Status::kOk);
    ASSERT_EQ(fw->control.send(f, clock.now_ns() + kNsPerS), Status::kOk);
    ASSERT_EQ(fw->control.send(a, clock.now_ns() + kNsPerS), Status::kOk);
    tick();
  }
  for (int i = 0; i < 50; ++i) tick();  // the last held frames time out
  EXPECT_EQ(node->counters().commands_accepted.value(), accepted);
  EXPECT_NEAR(node->drive(0).commanded_ratio, 0.4, 1e-4);
  const dp::security::AuthStreamCounters& c = node->command_auth().counters(0);
  EXPECT_EQ(c.mac_mismatch.value(), 10U);
  EXPECT_EQ(c.unauthenticated.value(), 20U);
  EXPECT_EQ(c.data_frames.value(), c.authentic.value() + c.unauthenticated.value());
}

TEST_F(PlantNodeTest, FeedbackAndHeartbeatsAreDecodableByTheFirmware) {
  const std::size_t n = plant->thruster_count();
  for (int i = 0; i < 100; ++i) {  // 5 s
    for (std::size_t k = 0; k < n; ++k) fw->command(k, true, 0.3, 0.5, clock.now_ns());
    tick();
  }
  std::map<std::uint32_t, int> ids;
  for (const auto& rx : fw->control_frames) ++ids[rx.frame.id];
  for (std::size_t k = 0; k < n; ++k) {
    const auto fb_id = dp::protocol::kIdThrusterFeedbackBase + static_cast<std::uint32_t>(k);
    const auto hb_id = dp::protocol::kIdHeartbeatBase + dp::protocol::kNodeThrusterBase +
                       static_cast<std::uint32_t>(k);
    EXPECT_NEAR(ids[fb_id], 50, 1) << "feedback 10 Hz, thruster " << k;
    EXPECT_NEAR(ids[hb_id], 50, 1) << "heartbeat 10 Hz, thruster " << k;
    const auto& slot = fw->inputs.thruster[k];
    ASSERT_TRUE(slot.ever()) << k;
    EXPECT_TRUE(slot.value.ready);
    EXPECT_FALSE(slot.value.fault);
    EXPECT_NEAR(slot.value.thrust_ratio, plant->thruster(k).thrust_N() / rated(k), 2e-2) << k;
    EXPECT_EQ(fw->inputs.heartbeat[dp::protocol::kNodeThrusterBase + k].value, 5U);
    EXPECT_TRUE(fw->decoder.thruster_e2e(k).valid());
  }
  EXPECT_EQ(fw->decoder.counters().e2e_rejected.value(), 0U);
  // Only the sync frame of each source is "not yet valid"; nothing else rejected.
  EXPECT_EQ(fw->decode_failures, n);
  // The azimuth thruster reports its (slewing) angle.
  for (std::size_t k = 0; k < n; ++k) {
    if (plant->thruster(k).spec().type == dp::plant::ThrusterType::kAzimuth) {
      EXPECT_NEAR(fw->inputs.thruster[k].value.azimuth_rad,
                  dp::wrap_to_two_pi(plant->thruster(k).azimuth_rad()), 0.05);
    }
  }

  // A trip shows as fault, not ready, heartbeat "stopped"; feedback loss stops the frames.
  plant->set_thruster_fault(0, dp::plant::ThrusterFault::kTrip);
  plant->set_thruster_fault(1, dp::plant::ThrusterFault::kFeedbackLoss);
  const auto suppressed = node->counters().feedback_suppressed.value();
  for (int i = 0; i < 20; ++i) {
    for (std::size_t k = 0; k < n; ++k) fw->command(k, true, 0.3, 0.5, clock.now_ns());
    tick();
  }
  EXPECT_TRUE(fw->inputs.thruster[0].value.fault);
  EXPECT_FALSE(fw->inputs.thruster[0].value.ready);
  EXPECT_EQ(fw->inputs.heartbeat[dp::protocol::kNodeThrusterBase].value, 4U);
  EXPECT_EQ(node->counters().feedback_suppressed.value(), suppressed + 10);
  EXPECT_FALSE(fw->decoder.thruster_e2e(1).valid());  // timed out at the firmware
}

TEST(CandumpLineTest, CanUtilsLogFormat) {
  dp::hal::CanFrame std_frame{};
  std_frame.id = 0x110;
  std_frame.dlc = 8;
  std_frame.data = {0x0A, 0x1B, 0x2C, 0x3D, 0x4E, 0x5F, 0x60, 0xFF};
  EXPECT_EQ(dp::sim::candump_line(1'502'979'132'106'111'000LL, "vcan1", std_frame),
            "(1502979132.106111) vcan1 110#0A1B2C3D4E5F60FF\n");
  dp::hal::CanFrame ext{};
  ext.id = dp::protocol::make_nmea2000_id(2, dp::protocol::kPgnPositionRapid, 10);
  ext.extended = true;
  ext.dlc = 8;
  EXPECT_EQ(dp::sim::candump_line(12'345'678'901LL, "vcan0", ext),
            "(0000000012.345678) vcan0 09F8010A#0000000000000000\n");
  dp::hal::CanFrame hb{};
  hb.id = 0x730;
  hb.dlc = 1;
  hb.data[0] = 5;
  EXPECT_EQ(dp::sim::candump_line(0, "control", hb), "(0000000000.000000) control 730#05\n");
  dp::hal::CanFrame empty{};
  empty.id = 0x7;
  EXPECT_EQ(dp::sim::candump_line(1, "x", empty), "(0000000000.000000) x 007#\n");
}

TEST_F(PlantNodeTest, LoggerWritesCsvWithUnitsAndABusLog) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("plant_node_log_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  {
    dp::sim::LogOptions lo;
    lo.dir = dir.string();
    lo.record_bus = true;
    lo.sensor_interface = "vcan0";
    lo.control_interface = "vcan1";
    dp::sim::PlantNodeLogger log(*node, lo);
    for (int i = 0; i < 40; ++i) {
      fw->command(0, true, 0.2, 0.0, clock.now_ns());
      const TimeNs now = clock.now_ns();
      tick();
      log.log_step(now);
    }
    EXPECT_GT(log.bus_frames_recorded(), 0U);
  }
  auto lines = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    std::vector<std::string> v;
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
  };
  const auto truth = lines(dir / "truth.csv");
  ASSERT_EQ(truth.size(), 41U);
  EXPECT_EQ(truth[0].rfind("time_s,clock_s,north_m,east_m,down_m,roll_rad", 0), 0U);
  EXPECT_NE(truth[0].find("tau_thr_x_N"), std::string::npos);
  EXPECT_NE(truth[0].find("tau_wind_n_Nm"), std::string::npos);
  const auto sensors = lines(dir / "sensors.csv");
  ASSERT_GT(sensors.size(), 10U);
  EXPECT_NE(sensors[0].find("latitude_deg"), std::string::npos);
  const auto commands = lines(dir / "commands.csv");
  EXPECT_EQ(commands.size(), 41U);
  EXPECT_NE(commands[0].find("demand_ratio"), std::string::npos);
  const auto thr = lines(dir / "thrusters.csv");
  EXPECT_EQ(thr.size(), 41U);
  EXPECT_NE(thr[0].find("_thrust_N"), std::string::npos);
  const auto bus = lines(dir / "bus.log");
  ASSERT_GT(bus.size(), 40U);
  const std::regex re(
      R"(^\(\d{10}\.\d{6}\) (vcan0 [0-9A-F]{8}|vcan1 [0-9A-F]{3})#([0-9A-F]{2})*$)");
  std::size_t sensor_lines = 0, control_lines = 0;
  for (const auto& l : bus) {
    EXPECT_TRUE(std::regex_match(l, re)) << l;
    (l.find(" vcan0 ") != std::string::npos ? sensor_lines : control_lines)++;
  }
  EXPECT_EQ(sensor_lines, node->counters().sensor_frames_sent.value());
  // Control: the node's own frames and the commands it received.
  EXPECT_EQ(control_lines, node->counters().control_frames_sent.value() +
                               node->counters().control_rx_frames.value());
  std::filesystem::remove_all(dir);
}

}  // namespace

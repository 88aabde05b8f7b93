// The datum that follows the ship (issue 14, EstimatorConfig::datum_follow_m). The package's
// datum is 60 N 2.5 E; the ship is somewhere else on Earth or sails away from it in STANDBY.
// Checked against a truth given in latitude/longitude: the estimate starts off Sydney with no
// site given, its latitude/longitude stay on the truth (no jump) when the datum moves, a run
// across the 180 deg meridian moves the datum across it, and a locked datum (DP engaged) stays.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>

#include "firmware/estimation/estimator.hpp"
#include "firmware/vessel/default_vessel.hpp"

namespace dp::estimation {
namespace {

constexpr double kDeg = dp::kRadPerDeg;

EstimatorConfig follow_config(double follow_m) {
  EstimatorConfig cfg;
  EXPECT_EQ(vessel::default_vessel_estimator_config(cfg), Status::kOk);
  EXPECT_DOUBLE_EQ(cfg.origin_lat_rad, 60.0 * kDeg);  // the package's datum
  cfg.datum_follow_m = follow_m;
  for (Vector3& arm : cfg.lever_arm_m) {
    arm.setZero();  // the antennas at the CO: the truth below is the CO's
  }
  return cfg;
}

// A ship sailing at `speed_m_s` on `heading_rad` from (lat0, lon0): the truth's own flat frame
// at the start point (accurate to mm over the few km of a test).
struct Truth {
  LocalFrame start;
  double heading_rad{0.0};
  double speed_m_s{0.0};
  [[nodiscard]] Vector2 ne(double t_s) const {
    return Vector2{std::cos(heading_rad), std::sin(heading_rad)} * speed_m_s * t_s;
  }
  void latlon(double t_s, double& lat, double& lon) const { start.to_geodetic(ne(t_s), lat, lon); }
};

EstimatorInput input(const EstimatorConfig& cfg, const Truth& truth, TimeNs now_ns, int k,
                     bool locked) {
  EstimatorInput in;
  in.now_ns = now_ns;
  const double t = static_cast<double>(now_ns) * 1e-9;
  double lat = 0.0;
  double lon = 0.0;
  truth.latlon(t, lat, lon);
  const double wiggle = (k % 2 == 0 ? 1.0 : -1.0) * 1e-9;  // never frozen
  for (std::size_t r = 0; r < cfg.position_count; ++r) {
    in.position[r] = PositionFix{true, now_ns, lat + wiggle, lon - wiggle};
  }
  for (std::size_t r = 0; r < cfg.heading_count; ++r) {
    in.heading[r] = HeadingMeasurement{true, now_ns, truth.heading_rad + wiggle};
  }
  in.datum_locked = locked;
  return in;
}

// Distance (m) between two points given in latitude/longitude, through a frame at the first.
double distance_m(double lat1, double lon1, double lat2, double lon2) {
  LocalFrame f;
  EXPECT_EQ(f.init(lat1, lon1), Status::kOk);
  return f.to_ned(lat2, lon2).norm();
}

TEST(DatumFollow, StartsAnywhereWithNoSiteGiven) {
  // Off Sydney, 14 000 km from the package's datum: the first fix moves the datum there.
  Truth truth;
  ASSERT_EQ(truth.start.init(-33.86 * kDeg, 151.21 * kDeg), Status::kOk);
  for (double follow : {0.0, 1000.0}) {
    const EstimatorConfig cfg = follow_config(follow);
    Estimator e;
    ASSERT_EQ(e.init(cfg), Status::kOk);
    EstimatorOutput out;
    const auto h_ns = static_cast<TimeNs>(std::llround(cfg.observer.period_s * 1e9));
    for (int k = 0; k < 100; ++k) {
      ASSERT_EQ(e.step(input(cfg, truth, k * h_ns, k, false), out), Status::kOk);
    }
    if (follow == 0.0) {
      // A fixed datum: every fix is 14 000 km out of range, no estimate.
      EXPECT_FALSE(out.valid);
      EXPECT_EQ(e.counters().datum_moves.value(), 0U);
      continue;
    }
    ASSERT_TRUE(out.valid);
    EXPECT_EQ(e.counters().datum_moves.value(), 1U);
    // The datum is the first fix on the 1e-5 deg grid (at most 0.56 m from it at 33.86 S).
    const double lat0 = e.frame().lat0_rad();
    const double lon0 = e.frame().lon0_rad();
    EXPECT_LE(distance_m(-33.86 * kDeg, 151.21 * kDeg, lat0, lon0), 0.56);
    EXPECT_NEAR(std::round(lat0 / kDeg / kDatumGridDeg) * kDatumGridDeg, lat0 / kDeg, 1e-9);
    EXPECT_LE(out.eta.head<2>().norm(), 1.0);  // the ship is at the datum
  }
}

// Sails 3.5 km east at 65 N from 179.99 E: across the meridian, the datum following it.
TEST(DatumFollow, FollowsAcrossTheMeridianWithoutAJump) {
  const EstimatorConfig cfg = follow_config(1000.0);
  Truth truth;
  ASSERT_EQ(truth.start.init(65.0 * kDeg, 179.99 * kDeg), Status::kOk);
  truth.heading_rad = 0.5 * kPi;  // east
  truth.speed_m_s = 2.0;
  Estimator e;
  ASSERT_EQ(e.init(cfg), Status::kOk);
  EstimatorOutput out;
  const auto h_ns = static_cast<TimeNs>(std::llround(cfg.observer.period_s * 1e9));
  double worst_error_m = 0.0;
  // Geodetic movement of the estimate in one period beyond the ship's (2 m/s): in the periods
  // the datum moved, against the worst of the others.
  double worst_step_at_move_m = 0.0;
  double worst_step_m = 0.0;
  std::uint64_t moves_seen = 0U;
  double prev_lat = 0.0;
  double prev_lon = 0.0;
  bool have_prev = false;
  const int steps = static_cast<int>(1750.0 / cfg.observer.period_s);  // 3.5 km
  for (int k = 0; k < steps; ++k) {
    const TimeNs now = k * h_ns;
    ASSERT_EQ(e.step(input(cfg, truth, now, k, false), out), Status::kOk);
    if (!out.valid) {
      continue;
    }
    double lat = 0.0;
    double lon = 0.0;
    e.frame().to_geodetic(out.eta.head<2>(), lat, lon);
    double tlat = 0.0;
    double tlon = 0.0;
    truth.latlon(static_cast<double>(now) * 1e-9, tlat, tlon);
    if (k * cfg.observer.period_s > 120.0) {  // after the observer caught up with the speed
      worst_error_m = std::max(worst_error_m, distance_m(tlat, tlon, lat, lon));
    }
    const std::uint64_t moves = e.counters().datum_moves.value();
    if (have_prev && k * cfg.observer.period_s > 120.0) {
      const double moved = distance_m(prev_lat, prev_lon, lat, lon);
      const double extra = std::fabs(moved - truth.speed_m_s * cfg.observer.period_s);
      double& worst = moves != moves_seen ? worst_step_at_move_m : worst_step_m;
      worst = std::max(worst, extra);
    }
    moves_seen = moves;
    prev_lat = lat;
    prev_lon = lon;
    have_prev = true;
    EXPECT_LE(out.eta.head<2>().norm(), 1000.0 + 1.0) << "the datum did not follow at " << k;
  }
  // The first fix (14 000 km from the package's datum), then 3.5 km in 1000 m steps: four
  // moves; the last one 3 km east of 179.99 E, across the meridian (-179.946 deg).
  EXPECT_EQ(e.counters().datum_moves.value(), 4U);
  EXPECT_GT(e.frame().lon0_rad(), -179.96 * kDeg);
  EXPECT_LT(e.frame().lon0_rad(), -179.93 * kDeg);
  EXPECT_LE(worst_error_m, 2.0);
  std::printf("per-period step beyond the ship's: %.4f m in a move, %.4f m otherwise\n",
              worst_step_at_move_m, worst_step_m);
  EXPECT_LE(worst_step_at_move_m, worst_step_m + 0.005) << "the estimate jumped at a move";
  EXPECT_EQ(e.positions().counters().jump_rejects.value(), 0U);
}

TEST(DatumFollow, ALockedDatumStaysAndMovesWhenUnlocked) {
  const EstimatorConfig cfg = follow_config(1000.0);
  Truth truth;
  ASSERT_EQ(truth.start.init(cfg.origin_lat_rad, cfg.origin_lon_rad), Status::kOk);
  truth.heading_rad = 0.0;  // north
  truth.speed_m_s = 2.0;
  Estimator e;
  ASSERT_EQ(e.init(cfg), Status::kOk);
  EstimatorOutput out;
  const auto h_ns = static_cast<TimeNs>(std::llround(cfg.observer.period_s * 1e9));
  int k = 0;
  for (; k < static_cast<int>(700.0 / cfg.observer.period_s); ++k) {  // 1400 m, locked (DP)
    ASSERT_EQ(e.step(input(cfg, truth, k * h_ns, k, true), out), Status::kOk);
  }
  ASSERT_TRUE(out.valid);
  EXPECT_EQ(e.counters().datum_moves.value(), 0U);
  EXPECT_NEAR(e.frame().lat0_rad(), cfg.origin_lat_rad, 1e-15);
  EXPECT_GT(out.eta.x(), 1350.0);
  double lat_before = 0.0;
  double lon_before = 0.0;
  e.frame().to_geodetic(out.eta.head<2>(), lat_before, lon_before);
  // Unlocked (STANDBY): the next period moves it to the ship.
  ASSERT_EQ(e.step(input(cfg, truth, k * h_ns, k, false), out), Status::kOk);
  EXPECT_EQ(e.counters().datum_moves.value(), 1U);
  EXPECT_LE(out.eta.head<2>().norm(), 2.0);
  double lat_after = 0.0;
  double lon_after = 0.0;
  e.frame().to_geodetic(out.eta.head<2>(), lat_after, lon_after);
  EXPECT_LE(distance_m(lat_before, lon_before, lat_after, lon_after), 0.3);  // one period at 2 m/s
}

TEST(DatumFollow, SetDatumMovesTheHeldPositions) {
  EstimatorConfig cfg = follow_config(0.0);
  Truth truth;
  ASSERT_EQ(truth.start.init(cfg.origin_lat_rad, cfg.origin_lon_rad), Status::kOk);
  Estimator e;
  EXPECT_EQ(e.set_datum(0.0, 0.0), Status::kNotInitialised);
  ASSERT_EQ(e.init(cfg), Status::kOk);
  EstimatorOutput out;
  const auto h_ns = static_cast<TimeNs>(std::llround(cfg.observer.period_s * 1e9));
  int k = 0;
  for (; k < 100; ++k) {
    ASSERT_EQ(e.step(input(cfg, truth, k * h_ns, k, false), out), Status::kOk);
  }
  ASSERT_TRUE(out.valid);
  EXPECT_LE(out.eta.head<2>().norm(), 0.1);
  // A datum 100 m north and 50 m east of the ship (a resume's persisted one, say).
  double lat = 0.0;
  double lon = 0.0;
  truth.start.to_geodetic(Vector2{100.0, 50.0}, lat, lon);
  ASSERT_EQ(e.set_datum(lat, lon), Status::kOk);
  ASSERT_EQ(e.step(input(cfg, truth, k * h_ns, k, false), out), Status::kOk);
  EXPECT_NEAR(out.eta.x(), -100.0, 0.6);  // the grid rounding: <= 0.56 m
  EXPECT_NEAR(out.eta.y(), -50.0, 0.6);
  EXPECT_EQ(e.positions().counters().jump_rejects.value(), 0U);
  EXPECT_EQ(e.set_datum(89.5 * kDeg, 0.0), Status::kInvalidArgument);  // no frame there
  EXPECT_EQ(e.set_datum(std::nan(""), 0.0), Status::kInvalidArgument);
}

TEST(DatumFollow, RefusesAFollowDistanceOutsideItsRange) {
  Estimator e;
  EXPECT_EQ(e.init(follow_config(50.0)), Status::kInvalidArgument);
  EXPECT_EQ(e.init(follow_config(2500.0)), Status::kInvalidArgument);
  EstimatorConfig cfg = follow_config(1000.0);
  cfg.position[0].range = 1500.0;  // the first fix after a move would fail the range test
  EXPECT_EQ(e.init(cfg), Status::kInvalidArgument);
  EXPECT_EQ(e.init(follow_config(1000.0)), Status::kOk);
}

}  // namespace
}  // namespace dp::estimation

// Issue 14: the receivers' own statement of their fix (PGN 129029) rules a fix out when the
// package does not accept its method or its HDOP; a receiver that states nothing is judged by
// the checks alone.
namespace dp::estimation {
namespace {

TEST(FixQuality, AFixTheReceiverDegradesIsRejected) {
  EstimatorConfig cfg = follow_config(0.0);
  cfg.fix_quality.accepted_methods = (1U << 2U) | (1U << 4U);  // DGNSS, RTK fixed
  cfg.fix_quality.max_hdop = 5.0;
  Truth truth;
  ASSERT_EQ(truth.start.init(cfg.origin_lat_rad, cfg.origin_lon_rad), Status::kOk);
  Estimator e;
  ASSERT_EQ(e.init(cfg), Status::kOk);
  EstimatorOutput out;
  const auto h_ns = static_cast<TimeNs>(std::llround(cfg.observer.period_s * 1e9));
  auto run = [&](int from, int to, std::uint8_t method, double hdop, bool known) {
    for (int k = from; k < to; ++k) {
      EstimatorInput in = input(cfg, truth, k * h_ns, k, false);
      in.position[0].quality_known = known;
      in.position[0].method = method;
      in.position[0].hdop_valid = true;
      in.position[0].hdop = hdop;
      ASSERT_EQ(e.step(in, out), Status::kOk);
    }
  };
  run(0, 50, 2U, 0.9, true);  // DGNSS: accepted
  EXPECT_EQ(e.positions().state(0), ReferenceState::kAccepted);
  run(50, 60, 1U, 0.9, true);  // autonomous: ruled out, the others carry on
  EXPECT_EQ(e.positions().state(0), ReferenceState::kQuality);
  EXPECT_TRUE(out.position_alarm[0]);
  EXPECT_FALSE(out.position_alarm[1]);
  EXPECT_EQ(e.positions().counters().quality_rejects.value(), 1U);  // one episode
  run(60, 70, 6U, 0.9, true);  // dead reckoning: still out (the same episode)
  EXPECT_EQ(e.positions().counters().quality_rejects.value(), 1U);
  run(70, 80, 4U, 0.9, true);  // RTK fixed: back
  EXPECT_EQ(e.positions().state(0), ReferenceState::kAccepted);
  run(80, 90, 4U, 7.5, true);  // HDOP 7.5 > 5: out
  EXPECT_EQ(e.positions().state(0), ReferenceState::kQuality);
  EXPECT_EQ(e.positions().counters().quality_rejects.value(), 2U);
  run(90, 100, 1U, 7.5, false);  // no statement (PGN 129029 timed out): the checks alone
  EXPECT_EQ(e.positions().state(0), ReferenceState::kAccepted);
  EXPECT_TRUE(out.valid);
  cfg.fix_quality.accepted_methods = 0U;
  EXPECT_EQ(e.init(cfg), Status::kInvalidArgument);  // nothing accepted: refused
}

// The stated HDOP above the nominal scales the fix's sigma (issue 14): HDOP 3 over nominal 1
// weighs 1/9; a nominal beyond max_hdop, or below 0.5, is refused.
TEST(FixQuality, AFixWithALargerHdopWeighsLess) {
  EstimatorConfig cfg = follow_config(0.0);
  cfg.fix_quality.max_hdop = 5.0;
  cfg.fix_quality.nominal_hdop = 1.0;
  Truth truth;
  ASSERT_EQ(truth.start.init(cfg.origin_lat_rad, cfg.origin_lon_rad), Status::kOk);
  Estimator e;
  ASSERT_EQ(e.init(cfg), Status::kOk);
  EstimatorOutput out;
  const auto h_ns = static_cast<TimeNs>(std::llround(cfg.observer.period_s * 1e9));
  auto run = [&](int from, int to, double hdop) {
    for (int k = from; k < to; ++k) {
      EstimatorInput in = input(cfg, truth, k * h_ns, k, false);
      for (std::size_t r = 0; r < cfg.position_count; ++r) {
        in.position[r].quality_known = true;
        in.position[r].method = 2U;
        in.position[r].hdop_valid = true;
        in.position[r].hdop = r == 0U ? hdop : 0.8;
      }
      ASSERT_EQ(e.step(in, out), Status::kOk);
    }
  };
  run(0, 50, 0.9);  // below the nominal: the nominal weight
  const double w0 = e.positions().weight(0) / e.positions().weight(1);
  run(50, 100, 3.0);
  const double w3 = e.positions().weight(0) / e.positions().weight(1);
  EXPECT_EQ(e.positions().state(0), ReferenceState::kAccepted);
  EXPECT_NEAR(w3 / w0, 1.0 / 9.0, 0.02);
  EXPECT_LT(e.positions().information_ratio(), 1.0);
  cfg.fix_quality.nominal_hdop = 6.0;
  EXPECT_EQ(e.init(cfg), Status::kInvalidArgument);
  cfg.fix_quality.nominal_hdop = 0.3;
  EXPECT_EQ(e.init(cfg), Status::kInvalidArgument);
  cfg.fix_quality.nominal_hdop = 0.0;  // off
  EXPECT_EQ(e.init(cfg), Status::kOk);
}

}  // namespace
}  // namespace dp::estimation

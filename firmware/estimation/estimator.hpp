// Estimation front end of the DP controller, once per control period:
//   heading references -> check/vote/fuse (HeadingReferences), dead reckoning on rate of turn
//   position references: lat/lon -> local NED (LocalFrame), lever arm with roll/pitch/heading,
//     check/vote/fuse (PositionReferences)
//   PassiveObserver (wave filter, bias, velocity) on the fused measurement and the known thrust
//   feed-forward: mu_hat (FluidMemory on nu_hat), wind force (WindModel on the apparent wind),
//     tau_env_hat = tau_wind + R^T b_hat  -> eq. (49): tau = u + mu_hat - tau_env_hat
// Slow position references (e.g. 1 Hz GNSS at a 10 Hz control rate): the last accepted fix is
// held (zero-order hold) and injected in the periods until the next fix is due (one fix interval,
// measured between fixes, at most position_hold_s; never in a period whose fresh fixes were all
// rejected, nor in place of a missing fix).
// Dead reckoning: with every position reference lost the observer runs on its model, the thrust
// and the frozen bias (alarm flag + counter); with every heading lost the heading is integrated
// from the rate of turn (alarm flag + counter).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/estimation/fluid_memory.hpp"
#include "firmware/estimation/geodesy.hpp"
#include "firmware/estimation/passive_observer.hpp"
#include "firmware/estimation/reference_set.hpp"
#include "firmware/estimation/wind_model.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"

namespace dp::estimation {

struct PositionFix {
  bool fresh{false};
  TimeNs stamp_ns{0};
  double lat_rad{0.0};  ///< WGS-84 latitude of the antenna
  double lon_rad{0.0};
  /// The receiver's own statement of the fix (NMEA 2000 PGN 129029, recent): its method (the
  /// PGN's code, 0..15: 1 autonomous, 2 DGNSS, 4 RTK fixed, 6 dead reckoning, ...) and HDOP.
  /// Unknown (no PGN 129029 from this receiver): the fix is judged by the checks alone.
  bool quality_known{false};
  std::uint8_t method{15U};
  bool hdop_valid{false};
  double hdop{0.0};
  /// The receiver's fixes arrive later than the other receivers' by more than the node's
  /// gnss_fix_max_lag (its stated fix time against theirs, when received): its data are old,
  /// and a fix it rules out. Set by DpNode; false without a comparison.
  bool late{false};
};

/// Which fixes a position reference may use by the receiver's own statement (issue 14): a fix
/// that degrades to autonomous or dead reckoning is not an RTK- or DGNSS-grade reference.
struct FixQualityConfig {
  /// Bit m: method m accepted (PositionFix::method). All bits: every method.
  std::uint16_t accepted_methods{0xFFFFU};
  double max_hdop{0.0};  ///< a fix with a larger HDOP is not used; 0 = no HDOP check. >= 0
  /// The HDOP the references' position sigma holds for: a fix stating a larger HDOP is
  /// weighted with sigma x HDOP / nominal_hdop (the horizontal error grows with HDOP at a given
  /// range error); 0 = no weighting. 0, or 0.5..max_hdop (when max_hdop > 0).
  double nominal_hdop{0.0};
};

struct HeadingMeasurement {
  bool fresh{false};
  TimeNs stamp_ns{0};
  double heading_rad{0.0};  ///< true heading, clockwise from north
};

struct EstimatorInput {
  TimeNs now_ns{0};
  std::array<PositionFix, kMaxReferences> position{};
  std::array<HeadingMeasurement, kMaxReferences> heading{};
  bool attitude_valid{false};
  double roll_rad{0.0};
  double pitch_rad{0.0};
  bool rate_of_turn_valid{false};
  double rate_of_turn_rad_s{0.0};
  bool wind_valid{false};
  double wind_speed_m_s{0.0};       ///< apparent wind speed
  double wind_angle_rad{0.0};       ///< apparent wind, from, relative to the bow, clockwise
  Vector3 thrust{Vector3::Zero()};  ///< body [X Y N] produced by the thrusters (allocation)
  /// The datum may not move this period (EstimatorConfig::datum_follow_m): DpNode sets it
  /// while DP is engaged or a resume is pending, when setpoints are held in the datum.
  bool datum_locked{false};
};

struct EstimatorOutput {
  Vector3 eta{Vector3::Zero()};          ///< low-frequency [x_N y_E psi] (NED)
  Vector3 nu{Vector3::Zero()};           ///< low-frequency [u v r] (body)
  Vector3 wave_motion{Vector3::Zero()};  ///< wave-frequency motion removed (NED)
  Vector3 bias_ned{Vector3::Zero()};
  Vector3 bias_body{Vector3::Zero()};  ///< R(psi)^T b
  Vector3 mu_hat{Vector3::Zero()};     ///< fluid memory (body)
  Vector3 tau_wind{Vector3::Zero()};   ///< wind feed-forward (body), low-passed (config)
  Vector3 tau_env{Vector3::Zero()};    ///< tau_wind + bias_body + tau_kinematics (eq. 49)
  /// The heading kinematics' equivalent load (body; zero when off, EstimatorConfig).
  Vector3 tau_kinematics{Vector3::Zero()};
  bool valid{false};                   ///< initialised from a first position and heading
  bool position_measured{false};       ///< a fused position entered the observer this period
  bool position_held{false};           ///< no fix this period: the last fix was injected (hold)
  bool dead_reckoning{false};          ///< every position reference lost (alarm)
  bool heading_dead_reckoning{false};  ///< every heading lost (alarm)
  std::array<bool, kMaxReferences> position_alarm{};
  std::array<bool, kMaxReferences> heading_alarm{};
};

struct EstimatorConfig {
  ObserverConfig observer{};
  FluidMemoryConfig memory{};
  WindModelConfig wind{};
  bool use_memory_in_observer{false};
  /// The local NED origin (datum), rounded to kDatumGridDeg at init.
  double origin_lat_rad{0.0};
  double origin_lon_rad{0.0};
  /// Datum that follows the ship (issue 14), m; 0 = the datum stays where init() put it. While
  /// the datum is not locked (EstimatorInput::datum_locked: STANDBY), it moves to the ship's
  /// position whenever the estimate is farther than this from it, and before the estimate
  /// starts, to the first fix farther than this: dpfw works anywhere on Earth with no site
  /// given, and the flat-earth frame (geodesy.hpp) stays accurate around the ship. A datum in
  /// force when DP is engaged is kept until DP is left. 0 or [100, 2000], and below half of
  /// every position reference's range (the first fixes pass the range test).
  double datum_follow_m{0.0};
  /// The receivers' own quality statement (PositionFix::quality_known): a fix it rules out is
  /// rejected (ReferenceState::kQuality, the position_ref_rejected alarm of that reference).
  FixQualityConfig fix_quality{};
  std::size_t position_count{0};
  std::array<ReferenceConfig, kMaxReferences> position{};
  std::array<Vector3, kMaxReferences> lever_arm_m{};
  std::size_t heading_count{0};
  std::array<ReferenceConfig, kMaxReferences> heading{};
  /// Longest zero-order hold of a position fix between fixes, s (>= 0; 0 = inject only at
  /// fixes).
  double position_hold_s{2.0};
  /// First-order low-pass on the wind feed-forward handed to the controller (tau_wind and
  /// tau_env of EstimatorOutput), s; 0 = unfiltered. The observer itself keeps the measured
  /// wind force (its model should see what acts on the hull). >= 0, finite.
  double wind_feedforward_time_constant_s{0.0};
  /// Position references slower than the control period: the observer's position injection
  /// is scaled by (period / fix interval)^exponent, so a 1 Hz fix, held for ten periods, does
  /// not pull the estimate as hard as ten 10 Hz fixes of the same noise would. 0 = off (the
  /// published observer); 0.5 = the scale of the noise's standard deviation. [0, 1].
  double slow_fix_gain_exponent{0.0};
  /// Heading kinematics feed-forward (issue 12), s; 0 = off. The gyro gives the Euler heading,
  /// whose rate is psi_dot = (q sin(phi) + r cos(phi)) / cos(theta), not the body yaw rate r of
  /// the 3-DOF model: under wave-frequency roll and pitch the product q sin(phi) has a
  /// low-frequency part (coning) that turns the heading without any yaw moment. With
  /// delta = theta_dot tan(phi) / cos(theta) (the r terms are second order), low-passed by a
  /// 2nd-order filter (natural frequency 1 / this time constant, damping below), the heading
  /// obeys the 3-DOF model with the known load M [0 0 delta_dot]' + D [0 0 delta]' (the model's
  /// M and D), which the observer takes as a known load and the controller cancels (tau_env).
  /// >= 0, finite.
  double heading_kinematics_time_constant_s{0.0};
  double heading_kinematics_damping{1.0};  ///< the filter's damping ratio, [0.3, 2]
};

struct EstimatorCounters {
  EventCounter dead_reckoning_entries;
  EventCounter heading_lost_entries;
  EventCounter rejected_inputs;  ///< non-finite thrust, attitude, rate or wind (input ignored)
  /// Periods predicted without measurements because steps were skipped (an overrun): the
  /// observer catches up with the time that passed (issue 13), at most kMaxCatchUpPeriods per
  /// step.
  EventCounter catch_up_periods;
  EventCounter catch_up_capped;  ///< steps after a gap longer than kMaxCatchUpPeriods + 1 periods
  EventCounter datum_moves;      ///< the datum moved to the ship (EstimatorConfig::datum_follow_m)
};

/// Longest gap (in periods, beyond the one a step covers) that a step predicts across; a longer
/// one is counted (catch_up_capped) and only this many are predicted. 1 s at 10 Hz.
inline constexpr int kMaxCatchUpPeriods = 10;

class Estimator {
 public:
  /// Validates every part (observer, memory, wind, origin, references, lever arms) and resets.
  /// kInvalidArgument on failure. O(memory pairs * order^3) once.
  [[nodiscard]] Status init(const EstimatorConfig& cfg) noexcept;
  /// One control period. kNotInitialised before init(). When in.now_ns is more than 1.5 periods
  /// after the previous step's (skipped steps), the observer first predicts, without
  /// measurements, for the whole periods in between (at most kMaxCatchUpPeriods), so it
  /// integrates the time that really passed, not one nominal period. O(1) (bounded catch-up).
  [[nodiscard]] Status step(const EstimatorInput& in, EstimatorOutput& out) noexcept;

  [[nodiscard]] const PositionReferences& positions() const noexcept { return positions_; }
  [[nodiscard]] const HeadingReferences& headings() const noexcept { return headings_; }
  [[nodiscard]] const PassiveObserver& observer() const noexcept { return observer_; }
  [[nodiscard]] const EstimatorCounters& counters() const noexcept { return counters_; }
  /// Moves the datum to (lat, lon), rounded to kDatumGridDeg, and every held position with it
  /// (as the follow does; a resume's persisted datum). kInvalidArgument beyond +-89 deg or
  /// non-finite; kNotInitialised before init(). O(1).
  [[nodiscard]] Status set_datum(double lat_rad, double lon_rad) noexcept;
  /// The local frame (its origin is the datum in force). O(1).
  [[nodiscard]] const LocalFrame& frame() const noexcept { return frame_; }

 private:
  // step() as stages, each a function of the previous one's output (issue 19).
  /// Inputs with non-finite thrust, attitude and rate removed (counted).
  struct CheckedInputs {
    Vector3 thrust{Vector3::Zero()};
    double roll_rad{0.0};
    double pitch_rad{0.0};
    bool attitude_ok{false};  ///< roll and pitch given and finite
    bool rate_of_turn_ok{false};
  };
  /// The heading that enters the observer: fused, or dead-reckoned on the rate of turn.
  struct HeadingFix {
    double heading_rad{0.0};
    bool fused{false};     ///< the heading references agreed this period
    bool measured{false};  ///< fused or dead-reckoned: the observer gets a heading
  };
  /// The fused position of the antennas' lever-arm-corrected fixes (CO, NED).
  struct PositionFixes {
    Vector2 fused{Vector2::Zero()};
    bool fused_ok{false};   ///< a fused fix this period
    bool any_fresh{false};  ///< some reference sent a fix (accepted or not)
    /// ReferenceSet::information_ratio of the fused fix: its stated accuracy (HDOP) against
    /// the nominal, the share of the position gain it gets.
    double information_ratio{1.0};
  };
  /// What the observer is corrected with this period.
  struct Injection {
    Vector3 y{Vector3::Zero()};
    std::array<bool, 3> measured{};
    double position_gain_scale{1.0};
    bool position_held{false};
  };
  [[nodiscard]] CheckedInputs check_inputs(const EstimatorInput& in) noexcept;
  /// The receiver's quality statement of a fix against cfg_.fix_quality. O(1).
  [[nodiscard]] bool fix_quality_ok(const PositionFix& f) const noexcept;
  /// Its stated HDOP over the nominal one (>= 1; 1 when unknown or weighting off). O(1).
  [[nodiscard]] double fix_sigma_scale(const PositionFix& f) const noexcept;
  /// The datum that follows the ship (EstimatorConfig::datum_follow_m). O(references).
  void follow_datum(const EstimatorInput& in) noexcept;
  /// Moves the datum to (lat, lon), rounded to the grid, and every held position with it. O(1).
  [[nodiscard]] bool move_datum(double lat_rad, double lon_rad) noexcept;
  [[nodiscard]] HeadingFix fuse_headings(const EstimatorInput& in, const CheckedInputs& c,
                                         double h) noexcept;
  [[nodiscard]] PositionFixes fuse_positions(const EstimatorInput& in, const CheckedInputs& c,
                                             const HeadingFix& heading) noexcept;
  [[nodiscard]] bool start(const PositionFixes& p, const HeadingFix& heading) noexcept;
  [[nodiscard]] Vector3 wind_force(const EstimatorInput& in) noexcept;
  /// Predicts across skipped steps (see step()). O(kMaxCatchUpPeriods).
  void catch_up(TimeNs now_ns, double h, const Vector3& thrust, const Vector3& tau_ff) noexcept;
  [[nodiscard]] Vector3 heading_kinematics_load(const CheckedInputs& c, double h) noexcept;
  [[nodiscard]] Injection injection(const PositionFixes& p, const HeadingFix& heading,
                                    TimeNs now_ns, double h) noexcept;
  void write_alarms(EstimatorOutput& out) const noexcept;

  EstimatorConfig cfg_{};
  LocalFrame frame_{};
  PassiveObserver observer_{};
  FluidMemory memory_{};
  WindModel wind_{};
  PositionReferences positions_{};
  HeadingReferences headings_{};
  Vector3 mu_hat_{Vector3::Zero()};
  Vector3 wind_ff_{Vector3::Zero()};  ///< low-passed wind feed-forward (body)
  bool wind_ff_started_{false};       ///< seeded with the first valid wind sample
  double last_pitch_rad_{0.0};        ///< heading kinematics: the previous period's pitch
  bool have_pitch_{false};
  double kin_x_{0.0};  ///< heading kinematics low-pass: delta (rad/s) and its rate (rad/s^2)
  double kin_v_{0.0};
  TimeNs last_step_ns_{0};  ///< in.now_ns of the previous started step (catch-up)
  bool have_last_step_{false};
  Vector2 last_fix_{Vector2::Zero()};  ///< last accepted fused fix (CO, NED m)
  TimeNs last_fix_ns_{0};
  double last_fix_information_{1.0};  ///< PositionFixes::information_ratio of last_fix_
  double fix_interval_s_{0.1};        ///< interval between the last two fixes (clamped), s
  bool have_fix_{false};
  bool hold_valid_{false};  ///< last_fix_ may still be injected
  double dr_heading_rad_{0.0};
  bool have_position_{false};
  bool have_heading_{false};
  bool started_{false};
  bool dead_reckoning_{false};
  /// Until then the slow-fix gain scale is off: after dead reckoning or a re-acquisition the
  /// estimate must catch up with the references at full gain, or their next fixes fail the
  /// jump test again (measured: four dead-reckoning entries for one 60 s loss).
  TimeNs full_gain_until_ns_{0};
  std::uint64_t reacquired_seen_{0};
  bool heading_dr_{false};
  bool initialised_{false};
  EstimatorCounters counters_{};
};

}  // namespace dp::estimation

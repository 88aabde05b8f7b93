// Applies a fault timeline to one plant: thruster faults through Plant::set_thruster_fault,
// sensor faults on the samples of each plant step before they are encoded. PlantNode owns one,
// so dp-sim (dpnode backend) and dp-plant-node inject the same faults the same way.
// Host code (exceptions, heap).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "sim_host/faults/fault_timeline.hpp"
#include "sim_host/plant/plant.hpp"

namespace dp::faults {

/// A fault started or cleared (plant time). Spikes start and clear on the same sample.
struct FaultEvent {
  double time_s{0.0};
  std::size_t fault{0};  ///< index into the timeline
  bool started{true};
};

struct InjectorCounters {
  std::uint64_t samples_altered{0};  ///< sensor samples whose values a fault changed
  std::uint64_t samples_dropped{0};  ///< samples sent as "not available" (dropout)
  std::uint64_t thruster_fault_changes{0};
};

class FaultInjector {
 public:
  FaultInjector() = default;  ///< no faults
  /// Resolves every unit against the plant (sensor present, thruster id known) and refuses a
  /// timeline the plant cannot carry: std::invalid_argument naming the fault and the reason.
  FaultInjector(const FaultTimeline& timeline, const plant::Plant& plant, std::uint64_t seed = 1);

  /// Before the plant steps to t_s: thruster faults that start or clear by then. O(faults).
  void apply_thrusters(double t_s, plant::Plant& plant);
  /// After the step: alters the step's samples (freeze, offset, drift, noise, spike) and notes
  /// dropouts. O(samples x faults).
  void apply_sensors(plant::SensorSamples& samples);
  /// True if a dropout covers sensor (kind, index) at t_s. O(faults).
  [[nodiscard]] bool dropped(UnitKind kind, std::size_t index, double t_s) const;
  /// The fix method GNSS receiver `index` states in PGN 129029 at t_s: a fix_degraded fault's,
  /// else `normal`. O(faults).
  [[nodiscard]] std::uint8_t gnss_method(std::size_t index, double t_s, std::uint8_t normal) const;
  /// The HDOP it states at t_s: a fix_degraded fault's `hdop`, else `normal`. O(faults).
  [[nodiscard]] double gnss_hdop(std::size_t index, double t_s, double normal) const;
  /// GNSS receiver `index`'s frames reach the bus this late at plant time t (latency), s; 0.
  [[nodiscard]] double gnss_latency_s(std::size_t index, double t_s) const;

  /// The address fault (address_change, address_taken) on sensor (kind, index) at t_s: the
  /// first active one in file order, or nullptr. O(faults).
  [[nodiscard]] const Fault* address_fault(UnitKind kind, std::size_t index, double t_s) const;

  [[nodiscard]] const FaultTimeline& timeline() const noexcept { return timeline_; }
  [[nodiscard]] const std::vector<FaultEvent>& events() const noexcept { return events_; }
  [[nodiscard]] const InjectorCounters& counters() const noexcept { return counters_; }

 private:
  struct State {
    std::size_t thruster{0};  ///< resolved plant index (thruster faults)
    bool started{false};
    bool cleared{false};
    bool spike_done{false};
    /// Freeze: the last value of each sensor index before the fault (channels a, b).
    std::array<std::optional<std::array<double, 2>>, 3> held{};
    /// Noise: extra standard deviation per channel (the configured one x sqrt(f^2 - 1)).
    std::array<double, 2> extra_std{};
  };
  [[nodiscard]] bool matches(const Fault& f, UnitKind kind, std::size_t index) const;
  /// Applies every fault on (kind, index) to the channels (a, b) of a sample at t_s, in file
  /// order. Values in the sample's own units (deg for latitude/longitude, rad, m/s).
  void alter(UnitKind kind, std::size_t index, double t_s, double& a, double& b);
  void note(double t_s, std::size_t i, bool started);

  FaultTimeline timeline_{};
  std::vector<State> state_;
  std::vector<FaultEvent> events_;
  InjectorCounters counters_{};
  std::mt19937_64 rng_{1};
};

}  // namespace dp::faults

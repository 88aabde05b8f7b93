// The built-in controllers: ONE table (kControllerTable), a row per controller with its config
// name and how it is set up from the node config. DpNode (which one runs), dpfw's config reader
// (the names it accepts) and dp-sim (its list of firmware kinds) all read this table, so adding a
// controller is its law under firmware/control/ plus one row here (and, for a new law type, its
// object in ControllerSet and its init function in controller_registry.cpp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "firmware/control/control_model.hpp"
#include "firmware/control/controller.hpp"
#include "firmware/control/nmpc_controller.hpp"
#include "firmware/control/pid_controller.hpp"
#include "hal/base/status.hpp"

namespace dp::app {

struct DpNodeConfig;  // dp_node.hpp, which includes this header for ControllerKind

/// A built-in controller: the index of its row in kControllerTable (no enumerators, so the
/// table is the only list). Get one by name: builtin_controller("pid") at compile time,
/// parse_controller_kind() at run time.
enum class ControllerKind : std::uint8_t {};

/// Storage of the built-in controllers (inside DpNode, so never on the heap): one object per law
/// type; init configures the one its row uses and hands it out as control::Controller.
struct ControllerSet {
  control::NmpcController<3> nmpc{};  ///< nmpc_paper, nmpc_constrained (DpNode runs N = 3)
  control::PidController pid{};
};

/// Configures the row's object in `set` from the node config (the control model built from
/// cfg.model_mass / model_damping, cfg.limits, the row's own params) and sets `out` to it.
/// kInvalidArgument if the law refuses the parameters (`out` unchanged).
using ControllerInitFn = Status (*)(const DpNodeConfig& cfg, const control::ControlModel& model,
                                    ControllerSet& set, control::Controller*& out) noexcept;

struct ControllerEntry {
  const char* name{nullptr};  ///< config name: dpfw's "controller_kind", dp-sim's controller.kind
  ControllerInitFn init{nullptr};
};

// The rows' init functions (controller_registry.cpp). Each O(its law's configure()).
[[nodiscard]] Status init_nmpc_paper(const DpNodeConfig& cfg, const control::ControlModel& model,
                                     ControllerSet& set, control::Controller*& out) noexcept;
[[nodiscard]] Status init_nmpc_constrained(const DpNodeConfig& cfg,
                                           const control::ControlModel& model, ControllerSet& set,
                                           control::Controller*& out) noexcept;
[[nodiscard]] Status init_pid(const DpNodeConfig& cfg, const control::ControlModel& model,
                              ControllerSet& set, control::Controller*& out) noexcept;

/// The table. A kind is its row's index; the first row is DpNodeConfig's default.
inline constexpr std::array kControllerTable{
    ControllerEntry{"nmpc_paper", &init_nmpc_paper},  // the paper's law, eq. (48) clipped
    ControllerEntry{"nmpc_constrained", &init_nmpc_constrained},  // its cost inside the box
    ControllerEntry{"pid", &init_pid},                            // Fossen's nonlinear PID baseline
};

inline constexpr std::size_t kControllerCount = kControllerTable.size();

/// True for a row of the table. O(1).
[[nodiscard]] constexpr bool is_builtin(ControllerKind kind) noexcept {
  return static_cast<std::size_t>(kind) < kControllerCount;
}

/// The row's name, "unknown" outside the table. O(1).
[[nodiscard]] constexpr const char* to_string(ControllerKind kind) noexcept {
  return is_builtin(kind) ? kControllerTable[static_cast<std::size_t>(kind)].name : "unknown";
}

/// The row called `name`; false (out unchanged) if none is. O(rows).
[[nodiscard]] constexpr bool parse_controller_kind(std::string_view name,
                                                   ControllerKind& out) noexcept {
  for (std::size_t i = 0U; i < kControllerCount; ++i) {
    if (name == kControllerTable[i].name) {
      out = static_cast<ControllerKind>(i);
      return true;
    }
  }
  return false;
}

namespace detail {
// Not constexpr on purpose: reaching it in builtin_controller() stops the compiler.
inline ControllerKind no_such_controller() noexcept {
  return ControllerKind{};
}
}  // namespace detail

/// The row called `name`, at compile time; an unknown name does not compile. O(rows).
[[nodiscard]] consteval ControllerKind builtin_controller(std::string_view name) noexcept {
  ControllerKind k{};
  return parse_controller_kind(name, k) ? k : detail::no_such_controller();
}

/// Sets up the controller of `kind` through its row (see ControllerInitFn). kInvalidArgument for
/// a kind outside the table or parameters its law refuses. O(the law's configure()).
[[nodiscard]] Status init_controller(ControllerKind kind, const DpNodeConfig& cfg,
                                     const control::ControlModel& model, ControllerSet& set,
                                     control::Controller*& out) noexcept;

}  // namespace dp::app

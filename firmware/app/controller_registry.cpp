#include "firmware/app/controller_registry.hpp"

#include "firmware/app/dp_node.hpp"

namespace dp::app {

namespace {

Status init_nmpc(const DpNodeConfig& cfg, const control::ControlModel& model,
                 control::NmpcMode mode, ControllerSet& set, control::Controller*& out) noexcept {
  control::NmpcParams p = cfg.nmpc;
  p.mode = mode;  // the row says the mode: DpNodeConfig::nmpc holds the tuning only
  if (set.nmpc.configure(model, p, cfg.limits) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  out = &set.nmpc;
  return Status::kOk;
}

}  // namespace

Status init_nmpc_paper(const DpNodeConfig& cfg, const control::ControlModel& model,
                       ControllerSet& set, control::Controller*& out) noexcept {
  return init_nmpc(cfg, model, control::NmpcMode::kPaper, set, out);
}

Status init_nmpc_constrained(const DpNodeConfig& cfg, const control::ControlModel& model,
                             ControllerSet& set, control::Controller*& out) noexcept {
  return init_nmpc(cfg, model, control::NmpcMode::kConstrained, set, out);
}

Status init_pid(const DpNodeConfig& cfg, const control::ControlModel& model, ControllerSet& set,
                control::Controller*& out) noexcept {
  if (set.pid.configure(model, cfg.pid, cfg.limits) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  out = &set.pid;
  return Status::kOk;
}

Status init_controller(ControllerKind kind, const DpNodeConfig& cfg,
                       const control::ControlModel& model, ControllerSet& set,
                       control::Controller*& out) noexcept {
  if (!is_builtin(kind)) {
    return Status::kInvalidArgument;
  }
  return kControllerTable[static_cast<std::size_t>(kind)].init(cfg, model, set, out);
}

}  // namespace dp::app

#include "sim_host/sil/peer_adapter.hpp"

#include <array>
#include <cstdio>
#include <stdexcept>

#include "sim_host/peer/ipopt_nmpc.hpp"
#include "sim_host/sil/controller_factory.hpp"

namespace dp::sil {

std::unique_ptr<control::Controller> make_peer_controller(const SilScenario& sc,
                                                          ControllerKind kind, RunInfo& info) {
  const control::ControlModel model = control_model(sc);
  control::ThrustLimits lim;
  lim.max_abs = sc.limits;
  control::NmpcParams paper;
  paper.horizon_s = sc.horizon_s;
  paper.lambda1 = sc.lambda1;
  paper.lambda2 = sc.lambda2;
  paper.lambda3 = sc.lambda3;
  paper.output_weight = sc.output_weight;
  peer::IpoptNmpcParams p;
  if (kind == ControllerKind::kIpoptPaperCost) {
    p = sc.has_shooting_intervals ? peer::paper_cost_params(paper, sc.shooting_intervals)
                                  : peer::paper_cost_params(paper);
  } else if (kind == ControllerKind::kIpoptLongHorizon) {
    p = peer::long_horizon_params(lim);
    if (sc.has_long_horizon) {
      p.horizon_s = sc.long_horizon_s;
    }
    if (sc.has_shooting_intervals) {
      p.intervals = sc.shooting_intervals;
      p.input_blocks = sc.shooting_intervals;
    }
  } else {
    throw std::runtime_error("not an IPOPT controller kind");
  }
  std::array<char, 200> buf{};
  std::snprintf(buf.data(), buf.size(),
                "IPOPT peer: horizon %.1f s, %d shooting intervals, %d input "
                "block(s)",
                p.horizon_s, p.intervals, p.input_blocks);
  info.notes.emplace_back(buf.data());
  try {
    return peer::make_ipopt_controller(model, p, lim);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("IPOPT peer refused its parameters: ") + e.what());
  }
}

void describe_peer(const control::Controller& controller, RunInfo& info) {
  const auto* ip = dynamic_cast<const peer::IpoptNmpc*>(&controller);
  if (ip == nullptr) {
    return;
  }
  const peer::IpoptSummary s = ip->summary();
  std::array<char, 240> buf{};
  std::snprintf(buf.data(), buf.size(),
                "IPOPT peer: %zu solves, %zu failures, mean %.1f iterations, solve time median "
                "%.2f ms, p99 %.2f ms, max %.2f ms",
                s.steps, s.failures, s.mean_iterations, s.median_solve_s * 1e3, s.p99_solve_s * 1e3,
                s.max_solve_s * 1e3);
  info.notes.emplace_back(buf.data());
}

}  // namespace dp::sil

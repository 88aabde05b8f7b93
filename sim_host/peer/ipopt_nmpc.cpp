// IPOPT multiple-shooting NMPC peer. See ipopt_nmpc.hpp.
#include "sim_host/peer/ipopt_nmpc.hpp"
#include "firmware/math/angles.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "sim_host/peer/jet2.hpp"
#include "sim_host/peer/shooting_model.hpp"

namespace dp::peer {
namespace {

using dp::Vector3;
using Ipopt::Index;
using Ipopt::Number;
using State6 = Eigen::Matrix<double, 6, 1>;
using J9 = Jet2<9>;

constexpr std::size_t kNx = 6;
constexpr std::size_t kNu = 3;
constexpr std::size_t kNw = kNx + kNu;  // local variables of one interval: z_k, v_b

// State scaling (decision z = x / scale): 1 m, 1 m, 0.01 rad, 0.1 m/s, 0.1 m/s, 0.001 rad/s.
constexpr std::array<double, 6> kStateScale{1.0, 1.0, 0.01, 0.1, 0.1, 0.001};

void require(bool ok, const std::string& what) {
  if (!ok) {
    throw std::invalid_argument("IpoptNmpc: " + what);
  }
}

bool finite_nonneg(const Vector3& v) {
  return v.allFinite() && (v.array() >= 0.0).all();
}

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "unknown";
}

// Derivatives of one interval with respect to its local variables w = (z_k, v_b).
struct IntervalEval {
  std::array<double, kNx> f{};                 // scaled end state
  double q{0.0};                               // running cost
  std::array<double, kNx * kNw> jac{};         // df_i/dw_j, row-major
  std::array<double, kNw> grad_q{};            // dq/dw
  std::array<double, kNx * kNw * kNw> hess{};  // d2 f_i / dw dw
  std::array<double, kNw * kNw> hess_q{};      // d2 q / dw dw
};

}  // namespace

// The NLP for IPOPT. Variables: [v_0 .. v_{B-1} (3 each), z_1 .. z_K (6 each)].
class ShootingNlp final : public Ipopt::TNLP {
 public:
  ShootingNlp(const IpoptNmpcParams& p, const control::ControlModel& model,
              const control::ThrustLimits& limits)
      : p_(p),
        k_(static_cast<std::size_t>(p.intervals)),
        b_(static_cast<std::size_t>(p.input_blocks)),
        nv_(kNu * b_),
        n_(nv_ + kNx * k_),
        rate_rows_((p.thrust_rate_limit.array() > 0.0).any() && b_ > 1 ? kNu * (b_ - 1) : 0),
        m_(kNx * k_ + rate_rows_),
        limits_(limits.max_abs),
        evals_(k_) {
    model_.drift = model.drift();
    model_.mass_inv = model.mass_inv();
    model_.state_scale = kStateScale;
    model_.input_scale = limits.max_abs;
    model_.q_output = p.q_output;
    model_.r_input = p.r_input;
    model_.interval_s = p.horizon_s / static_cast<double>(p.intervals);
    model_.substeps = p.rk4_substeps;
    // Largest change of a scaled input between consecutive blocks (h apart); no limit: 1e19.
    for (std::size_t i = 0; i < kNu; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      const double r = p.thrust_rate_limit(ii);
      block_step_[i] = r > 0.0 ? r * model_.interval_s / limits_(ii) : 1e19;
    }
    x_.assign(n_, 0.0);
    lo_.assign(n_, -1e19);
    hi_.assign(n_, 1e19);
    build_structure();
  }

  // ---- problem data for one solve ----
  /// tau_last: the thrust commanded one control period (dt_s) ago; with a thrust rate limit the
  /// first block stays within rate * dt_s of it (the thrusters cannot follow a faster change).
  void set_problem(const State6& x0, const Vector3& eta_target, const Vector3& feed_forward,
                   const Vector3& tau_last, double dt_s) {
    for (std::size_t i = 0; i < kNx; ++i) {
      z0_[i] = x0(static_cast<Eigen::Index>(i)) / kStateScale[i];
    }
    model_.eta_target = eta_target;
    model_.input_cost_offset = p_.cost_on_thrust ? feed_forward : Vector3::Zero().eval();
    for (std::size_t b = 0; b < b_; ++b) {
      for (std::size_t i = 0; i < kNu; ++i) {
        const auto ii = static_cast<Eigen::Index>(i);
        double lo = -limits_(ii);
        double hi = limits_(ii);
        const double r = p_.thrust_rate_limit(ii);
        if (b == 0 && r > 0.0) {
          // tau_last is inside the box (it was clipped to it), so the interval is not empty.
          const double d = r * std::max(dt_s, 0.0);
          lo = std::max(lo, std::min(tau_last(ii) - d, hi));
          hi = std::min(hi, std::max(tau_last(ii) + d, lo));
        }
        lo_[kNu * b + i] = (lo - feed_forward(ii)) / limits_(ii);
        hi_[kNu * b + i] = (hi - feed_forward(ii)) / limits_(ii);
      }
    }
  }

  /// Initial point: the given scaled input blocks (clipped into the box), states by forward
  /// simulation from x0.
  void set_initial_inputs(const std::vector<Vector3>& v_init) {
    for (std::size_t b = 0; b < b_; ++b) {
      for (std::size_t i = 0; i < kNu; ++i) {
        const std::size_t j = kNu * b + i;
        x_[j] = std::clamp(v_init[b](static_cast<Eigen::Index>(i)), lo_[j], hi_[j]);
      }
    }
    std::array<double, kNx> z = z0_;
    for (std::size_t k = 0; k < k_; ++k) {
      const std::array<double, kNu> v = input(x_.data(), block(k));
      std::array<double, kNx> zn{};
      double q = 0.0;
      model_.step(z, v, zn, q);
      for (std::size_t i = 0; i < kNx; ++i) {
        x_[state_index(k + 1, i)] = zn[i];
      }
      z = zn;
    }
    have_multipliers_ = false;
  }

  void set_multipliers_from_last() { have_multipliers_ = solved_; }

  // ---- results ----
  [[nodiscard]] const std::vector<double>& solution() const { return x_; }
  [[nodiscard]] Ipopt::SolverReturn solver_return() const { return ret_; }
  [[nodiscard]] double objective() const { return obj_; }
  [[nodiscard]] bool solved() const { return solved_; }
  [[nodiscard]] std::size_t blocks() const { return b_; }
  [[nodiscard]] std::size_t intervals() const { return k_; }
  [[nodiscard]] Vector3 physical_input(std::size_t b) const {
    return Vector3{x_[kNu * b] * limits_(0), x_[kNu * b + 1] * limits_(1),
                   x_[kNu * b + 2] * limits_(2)};
  }
  [[nodiscard]] bool at_bound(std::size_t j, double rel) const {
    return x_[j] <= lo_[j] + rel || x_[j] >= hi_[j] - rel;
  }
  [[nodiscard]] State6 physical_state(std::size_t k) const {
    State6 s;
    for (std::size_t i = 0; i < kNx; ++i) {
      s(static_cast<Eigen::Index>(i)) = (k == 0 ? z0_[i] : x_[state_index(k, i)]) * kStateScale[i];
    }
    return s;
  }
  [[nodiscard]] const ShootingModel& model() const { return model_; }

  // ---- Ipopt::TNLP ----
  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Index>(n_);
    m = static_cast<Index>(m_);
    nnz_jac_g = static_cast<Index>(jac_rows_.size());
    nnz_h_lag = static_cast<Index>(hess_rows_.size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index /*n*/, Number* x_l, Number* x_u, Index /*m*/, Number* g_l,
                       Number* g_u) override {
    std::copy(lo_.begin(), lo_.end(), x_l);
    std::copy(hi_.begin(), hi_.end(), x_u);
    std::fill(g_l, g_l + m_, 0.0);
    std::fill(g_u, g_u + m_, 0.0);
    for (std::size_t r = 0; r < rate_rows_; ++r) {
      g_l[kNx * k_ + r] = -block_step_[r % kNu];
      g_u[kNx * k_ + r] = block_step_[r % kNu];
    }
    return true;
  }

  bool get_starting_point(Index /*n*/, bool init_x, Number* x, bool init_z, Number* z_l,
                          Number* z_u, Index /*m*/, bool init_lambda, Number* lambda) override {
    if (init_x) {
      std::copy(x_.begin(), x_.end(), x);
    }
    if (init_z || init_lambda) {
      if (!have_multipliers_) {
        return false;
      }
      if (init_z) {
        std::copy(zl_.begin(), zl_.end(), z_l);
        std::copy(zu_.begin(), zu_.end(), z_u);
      }
      if (init_lambda) {
        std::copy(lam_.begin(), lam_.end(), lambda);
      }
    }
    return true;
  }

  bool eval_f(Index /*n*/, const Number* x, bool new_x, Number& obj_value) override {
    evaluate(x, new_x, false);
    double f = terminal_cost(x);
    for (std::size_t k = 0; k < k_; ++k) {
      f += evals_[k].q;
    }
    obj_value = f;
    return std::isfinite(f);
  }

  bool eval_grad_f(Index /*n*/, const Number* x, bool new_x, Number* grad_f) override {
    evaluate(x, new_x, true);
    std::fill(grad_f, grad_f + n_, 0.0);
    for (std::size_t k = 0; k < k_; ++k) {
      const auto idx = local_indices(k);
      for (std::size_t a = 0; a < kNw; ++a) {
        if (idx[a] >= 0) {
          grad_f[idx[a]] += evals_[k].grad_q[a];
        }
      }
    }
    const auto [pe, pv] = terminal_weights();
    for (std::size_t i = 0; i < kNx; ++i) {
      const std::size_t j = state_index(k_, i);
      const double s = kStateScale[i];
      const double w =
          i < 3 ? pe(static_cast<Eigen::Index>(i)) : pv(static_cast<Eigen::Index>(i - 3));
      const double target = i < 3 ? model_.eta_target(static_cast<Eigen::Index>(i)) : 0.0;
      grad_f[j] += w * s * (s * x[j] - target);
    }
    return true;
  }

  bool eval_g(Index /*n*/, const Number* x, bool new_x, Index /*m*/, Number* g) override {
    evaluate(x, new_x, false);
    for (std::size_t k = 0; k < k_; ++k) {
      for (std::size_t i = 0; i < kNx; ++i) {
        g[kNx * k + i] = evals_[k].f[i] - x[state_index(k + 1, i)];
      }
    }
    // Rate rows: v_{b+1} - v_b (linear).
    for (std::size_t r = 0; r < rate_rows_; ++r) {
      g[kNx * k_ + r] = x[r + kNu] - x[r];
    }
    return true;
  }

  bool eval_jac_g(Index /*n*/, const Number* x, bool new_x, Index /*m*/, Index /*nele_jac*/,
                  Index* i_row, Index* j_col, Number* values) override {
    if (values == nullptr) {
      std::copy(jac_rows_.begin(), jac_rows_.end(), i_row);
      std::copy(jac_cols_.begin(), jac_cols_.end(), j_col);
      return true;
    }
    evaluate(x, new_x, true);
    std::size_t e = 0;
    for (std::size_t k = 0; k < k_; ++k) {
      const std::size_t a0 = k == 0 ? kNx : 0;  // z_0 is fixed
      for (std::size_t i = 0; i < kNx; ++i) {
        for (std::size_t a = a0; a < kNw; ++a) {
          values[e++] = evals_[k].jac[i * kNw + a];
        }
        values[e++] = -1.0;
      }
    }
    for (std::size_t r = 0; r < rate_rows_; ++r) {
      values[e++] = 1.0;
      values[e++] = -1.0;
    }
    return true;
  }

  bool eval_h(Index /*n*/, const Number* x, bool new_x, Number obj_factor, Index /*m*/,
              const Number* lambda, bool /*new_lambda*/, Index /*nele_hess*/, Index* i_row,
              Index* j_col, Number* values) override {
    if (values == nullptr) {
      std::copy(hess_rows_.begin(), hess_rows_.end(), i_row);
      std::copy(hess_cols_.begin(), hess_cols_.end(), j_col);
      return true;
    }
    evaluate(x, new_x, true);
    std::fill(values, values + hess_rows_.size(), 0.0);
    for (std::size_t k = 0; k < k_; ++k) {
      const IntervalEval& ev = evals_[k];
      const auto& pos = hess_pos_[k];
      for (std::size_t a = 0; a < kNw; ++a) {
        for (std::size_t c = 0; c < kNw; ++c) {
          const int p = pos[a * kNw + c];
          if (p < 0) {
            continue;
          }
          double v = obj_factor * ev.hess_q[a * kNw + c];
          for (std::size_t i = 0; i < kNx; ++i) {
            v += lambda[kNx * k + i] * ev.hess[(i * kNw + a) * kNw + c];
          }
          values[p] += v;
        }
      }
    }
    const auto [pe, pv] = terminal_weights();
    for (std::size_t i = 0; i < kNx; ++i) {
      const double s = kStateScale[i];
      const double w =
          i < 3 ? pe(static_cast<Eigen::Index>(i)) : pv(static_cast<Eigen::Index>(i - 3));
      values[terminal_pos_[i]] += obj_factor * w * s * s;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index /*n*/, const Number* x,
                         const Number* z_l, const Number* z_u, Index /*m*/, const Number* /*g*/,
                         const Number* lambda, Number obj_value, const Ipopt::IpoptData* /*d*/,
                         Ipopt::IpoptCalculatedQuantities* /*q*/) override {
    ret_ = status;
    obj_ = obj_value;
    solved_ = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    std::copy(x, x + n_, x_.begin());
    zl_.assign(z_l, z_l + n_);
    zu_.assign(z_u, z_u + n_);
    lam_.assign(lambda, lambda + m_);
  }

 private:
  [[nodiscard]] std::size_t block(std::size_t k) const { return b_ == 1 ? 0 : k; }
  [[nodiscard]] std::size_t state_index(std::size_t k, std::size_t i) const {
    return nv_ + kNx * (k - 1) + i;  // k = 1..K
  }
  [[nodiscard]] static std::array<double, kNu> input(const double* x, std::size_t b) {
    return {x[kNu * b], x[kNu * b + 1], x[kNu * b + 2]};
  }
  // Global index of each local variable of interval k (-1: the fixed z_0).
  [[nodiscard]] std::array<int, kNw> local_indices(std::size_t k) const {
    std::array<int, kNw> idx{};
    for (std::size_t i = 0; i < kNx; ++i) {
      idx[i] = k == 0 ? -1 : static_cast<int>(state_index(k, i));
    }
    for (std::size_t i = 0; i < kNu; ++i) {
      idx[kNx + i] = static_cast<int>(kNu * block(k) + i);
    }
    return idx;
  }
  [[nodiscard]] std::pair<Vector3, Vector3> terminal_weights() const {
    return {p_.p_terminal, p_.p_velocity};
  }
  [[nodiscard]] double terminal_cost(const double* x) const {
    double c = 0.0;
    for (std::size_t i = 0; i < kNx; ++i) {
      const double xi = kStateScale[i] * x[state_index(k_, i)];
      const auto ii = static_cast<Eigen::Index>(i < 3 ? i : i - 3);
      if (i < 3) {
        const double e = xi - model_.eta_target(ii);
        c += 0.5 * p_.p_terminal(ii) * e * e;
      } else {
        c += 0.5 * p_.p_velocity(ii) * xi * xi;
      }
    }
    return c;
  }

  void build_structure() {
    for (std::size_t k = 0; k < k_; ++k) {
      const auto idx = local_indices(k);
      for (std::size_t i = 0; i < kNx; ++i) {
        for (std::size_t a = 0; a < kNw; ++a) {
          if (idx[a] >= 0) {
            jac_rows_.push_back(static_cast<Index>(kNx * k + i));
            jac_cols_.push_back(idx[a]);
          }
        }
        jac_rows_.push_back(static_cast<Index>(kNx * k + i));
        jac_cols_.push_back(static_cast<Index>(state_index(k + 1, i)));
      }
    }
    // Rate rows r = 3 b + i: d/dv_{b+1,i} = 1, d/dv_{b,i} = -1 (v_{b,i} is variable 3 b + i).
    for (std::size_t r = 0; r < rate_rows_; ++r) {
      jac_rows_.push_back(static_cast<Index>(kNx * k_ + r));
      jac_cols_.push_back(static_cast<Index>(r + kNu));
      jac_rows_.push_back(static_cast<Index>(kNx * k_ + r));
      jac_cols_.push_back(static_cast<Index>(r));
    }
    std::map<std::pair<int, int>, int> where;
    auto entry = [&](int r, int c) {
      const auto key = std::make_pair(std::max(r, c), std::min(r, c));
      const auto it = where.find(key);
      if (it != where.end()) {
        return it->second;
      }
      const int p = static_cast<int>(hess_rows_.size());
      where.emplace(key, p);
      hess_rows_.push_back(key.first);
      hess_cols_.push_back(key.second);
      return p;
    };
    hess_pos_.assign(k_, {});
    for (std::size_t k = 0; k < k_; ++k) {
      const auto idx = local_indices(k);
      auto& pos = hess_pos_[k];
      pos.fill(-1);
      for (std::size_t a = 0; a < kNw; ++a) {
        for (std::size_t c = 0; c <= a; ++c) {
          if (idx[a] >= 0 && idx[c] >= 0) {
            // Each unordered pair once (a >= c); the lower-triangle slot is shared.
            pos[a * kNw + c] = entry(idx[a], idx[c]);
          }
        }
      }
    }
    for (std::size_t i = 0; i < kNx; ++i) {
      const int j = static_cast<int>(state_index(k_, i));
      terminal_pos_[i] = entry(j, j);
    }
  }

  void evaluate(const double* x, bool new_x, bool derivs) {
    if (new_x) {
      have_values_ = false;
      have_derivs_ = false;
    }
    if (derivs ? have_derivs_ : have_values_) {
      return;
    }
    for (std::size_t k = 0; k < k_; ++k) {
      IntervalEval& ev = evals_[k];
      const std::size_t b = block(k);
      if (!derivs) {
        std::array<double, kNx> z{};
        for (std::size_t i = 0; i < kNx; ++i) {
          z[i] = k == 0 ? z0_[i] : x[state_index(k, i)];
        }
        model_.step(z, input(x, b), ev.f, ev.q);
        continue;
      }
      std::array<J9, kNx> z;
      for (std::size_t i = 0; i < kNx; ++i) {
        z[i] = k == 0 ? J9(z0_[i]) : J9::variable(x[state_index(k, i)], i);
      }
      std::array<J9, kNu> v;
      for (std::size_t i = 0; i < kNu; ++i) {
        v[i] = J9::variable(x[kNu * b + i], kNx + i);
      }
      std::array<J9, kNx> zn;
      J9 q;
      model_.step(z, v, zn, q);
      for (std::size_t i = 0; i < kNx; ++i) {
        ev.f[i] = zn[i].v;
        std::copy(zn[i].g.begin(), zn[i].g.end(), ev.jac.begin() + static_cast<long>(i * kNw));
        std::copy(zn[i].h.begin(), zn[i].h.end(),
                  ev.hess.begin() + static_cast<long>(i * kNw * kNw));
      }
      ev.q = q.v;
      ev.grad_q = q.g;
      ev.hess_q = q.h;
    }
    have_values_ = true;
    have_derivs_ = derivs || have_derivs_;
  }

  IpoptNmpcParams p_;
  std::size_t k_;
  std::size_t b_;
  std::size_t nv_;
  std::size_t n_;
  std::size_t rate_rows_;  // linear constraints on consecutive input blocks (thrust rate limit)
  std::size_t m_;
  ShootingModel model_;
  std::array<double, kNu> block_step_{};
  Vector3 limits_{Vector3::Ones()};
  std::array<double, kNx> z0_{};
  std::vector<double> x_;
  std::vector<double> lo_;
  std::vector<double> hi_;
  std::vector<double> zl_;
  std::vector<double> zu_;
  std::vector<double> lam_;
  bool have_multipliers_{false};
  std::vector<IntervalEval> evals_;
  bool have_values_{false};
  bool have_derivs_{false};
  std::vector<Index> jac_rows_;
  std::vector<Index> jac_cols_;
  std::vector<Index> hess_rows_;
  std::vector<Index> hess_cols_;
  std::vector<std::array<int, kNw * kNw>> hess_pos_;
  std::array<int, kNx> terminal_pos_{};
  Ipopt::SolverReturn ret_{Ipopt::INTERNAL_ERROR};
  double obj_{0.0};
  bool solved_{false};
};

struct IpoptNmpc::Impl {
  Ipopt::SmartPtr<ShootingNlp> nlp;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Vector3 limits{Vector3::Ones()};
  std::vector<Vector3> prev_v;  // scaled input blocks of the last successful solve
  bool have_prev{false};
  Vector3 tau_last{Vector3::Zero()};     // the last commanded thrust (zero after a failure)
  Vector3 ff_filtered{Vector3::Zero()};  // low-passed mu_hat - tau_env_hat
  bool have_ff{false};
  control::ControlModel model;
  Vector3 d_hat{Vector3::Zero()};    // estimated missing force [N, N, N m], body
  Vector3 nu_prev{Vector3::Zero()};  // for the one-step velocity prediction
  Vector3 u_prev{Vector3::Zero()};
  bool have_obs{false};
};

IpoptNmpcKind parse_ipopt_kind(std::string_view name) {
  if (name == "ipopt_paper_cost" || name == "paper_cost") {
    return IpoptNmpcKind::kPaperCost;
  }
  if (name == "ipopt_long_horizon" || name == "long_horizon") {
    return IpoptNmpcKind::kLongHorizon;
  }
  throw std::invalid_argument("unknown IPOPT controller '" + std::string(name) +
                              "' (expected ipopt_paper_cost or ipopt_long_horizon)");
}

const char* to_string(IpoptNmpcKind kind) noexcept {
  return kind == IpoptNmpcKind::kPaperCost ? "ipopt_paper_cost" : "ipopt_long_horizon";
}

IpoptNmpcParams paper_cost_params(const control::NmpcParams& paper, int intervals) {
  require(std::isfinite(paper.horizon_s) && paper.horizon_s > 0.0, "paper T must be > 0");
  require(std::isfinite(paper.lambda2) && paper.lambda2 > 0.0, "lambda2 must be > 0");
  require(std::isfinite(paper.lambda1) && paper.lambda1 >= 0.0, "lambda1 must be >= 0");
  require(std::isfinite(paper.lambda3) && paper.lambda3 >= 0.0, "lambda3 must be >= 0");
  require(paper.output_weight.allFinite() && (paper.output_weight.array() > 0.0).all(),
          "output_weight must be > 0");
  IpoptNmpcParams p;
  p.horizon_s = paper.horizon_s;
  p.intervals = intervals;
  p.rk4_substeps = 1;
  p.input_blocks = 1;
  p.q_output = paper.lambda2 * paper.output_weight;
  p.p_terminal = paper.lambda1 * paper.output_weight;
  p.r_input = Vector3::Constant(paper.lambda3);
  p.p_velocity = Vector3::Zero();
  return p;
}

IpoptNmpcParams long_horizon_params(const control::ThrustLimits& limits) {
  require(limits.max_abs.allFinite() && (limits.max_abs.array() > 0.0).all(), "limits must be > 0");
  constexpr double kMPerRad = dp::kDegPerRad;  // 1 deg weighs like 1 m
  IpoptNmpcParams p;
  p.horizon_s = 60.0;
  p.intervals = 30;
  p.rk4_substeps = 1;
  p.input_blocks = 30;
  // The stage cost is the common closed-loop cost (sim_host/scenarios/README.md) up to the
  // factor 1/2: e_N^2 + e_E^2 + (57.3 e_psi)^2 + 100 sum_i (tau_i / limit_i)^2, on the thrust.
  p.q_output = Vector3{1.0, 1.0, kMPerRad * kMPerRad};
  p.r_input = 100.0 * limits.max_abs.cwiseAbs2().cwiseInverse();
  p.cost_on_thrust = true;
  p.p_terminal = 20.0 * p.q_output;
  // 1 m/s at the end of the horizon weighs like 10 m of terminal position error (1 deg/s like
  // 10 deg).
  p.p_velocity = 100.0 * p.p_terminal;
  // Longer than the wave periods (8.5 s in condition 1), shorter than the move (README).
  p.feed_forward_time_constant_s = 20.0;
  p.disturbance_time_constant_s = 30.0;
  return p;
}

IpoptNmpc::IpoptNmpc(const control::ControlModel& model, const IpoptNmpcParams& params,
                     const control::ThrustLimits& limits)
    : params_(params), impl_(std::make_unique<Impl>()) {
  require(model.valid(), "control model not valid (ControlModel::init)");
  require(std::isfinite(params.horizon_s) && params.horizon_s > 0.0, "horizon_s must be > 0");
  require(params.intervals >= 1 && params.intervals <= 200, "intervals must be in 1..200");
  require(params.rk4_substeps >= 1 && params.rk4_substeps <= 50, "rk4_substeps must be in 1..50");
  require(params.input_blocks == 1 || params.input_blocks == params.intervals,
          "input_blocks must be 1 or intervals");
  require(finite_nonneg(params.q_output), "q_output must be finite and >= 0");
  require(finite_nonneg(params.r_input), "r_input must be finite and >= 0");
  require(finite_nonneg(params.p_terminal), "p_terminal must be finite and >= 0");
  require(finite_nonneg(params.p_velocity), "p_velocity must be finite and >= 0");
  require(finite_nonneg(params.thrust_rate_limit), "thrust_rate_limit must be finite and >= 0");
  require(std::isfinite(params.feed_forward_time_constant_s) &&
              params.feed_forward_time_constant_s >= 0.0,
          "feed_forward_time_constant_s must be finite and >= 0");
  require(std::isfinite(params.disturbance_time_constant_s) &&
              params.disturbance_time_constant_s >= 0.0,
          "disturbance_time_constant_s must be finite and >= 0");
  require((params.q_output.array() > 0.0).any() || (params.p_terminal.array() > 0.0).any(),
          "q_output or p_terminal must have a positive entry");
  require(params.max_iterations >= 1, "max_iterations must be >= 1");
  require(std::isfinite(params.tolerance) && params.tolerance > 0.0, "tolerance must be > 0");
  require(std::isfinite(params.max_cpu_time_s) && params.max_cpu_time_s > 0.0,
          "max_cpu_time_s must be > 0");
  require(limits.max_abs.allFinite() && (limits.max_abs.array() > 0.0).all(),
          "limits must be finite and > 0");

  impl_->limits = limits.max_abs;
  impl_->model = model;
  impl_->nlp = new ShootingNlp(params, model, limits);
  impl_->app = IpoptApplicationFactory();
  auto& o = *impl_->app->Options();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  o.SetIntegerValue("max_iter", params.max_iterations);
  o.SetNumericValue("tol", params.tolerance);
  o.SetNumericValue("max_cpu_time", params.max_cpu_time_s);
  o.SetStringValue("hessian_approximation", params.exact_hessian ? "exact" : "limited-memory");
  o.SetStringValue("mu_strategy", "adaptive");
  o.SetNumericValue("warm_start_bound_push", 1e-6);
  o.SetNumericValue("warm_start_mult_bound_push", 1e-6);
  o.SetNumericValue("warm_start_slack_bound_push", 1e-6);
  if (impl_->app->Initialize() != Ipopt::Solve_Succeeded) {
    throw std::invalid_argument("IpoptNmpc: IPOPT initialisation failed");
  }
  impl_->prev_v.assign(static_cast<std::size_t>(params.input_blocks), Vector3::Zero());
  times_.reserve(8192);
  iterations_.reserve(8192);
}

IpoptNmpc::~IpoptNmpc() = default;

void IpoptNmpc::reset() noexcept {
  impl_->have_prev = false;
}

Vector3 IpoptNmpc::disturbance_estimate() const noexcept {
  return impl_->d_hat;
}

Status IpoptNmpc::step(const control::ControllerInput& in, double dt_s,
                       control::ControllerOutput& out) noexcept {
  const auto t0 = std::chrono::steady_clock::now();
  out = control::ControllerOutput{};
  IpoptSolveStats st;
  Status result = Status::kOk;
  try {
    const bool finite = in.eta.allFinite() && in.nu.allFinite() && in.eta_d.allFinite() &&
                        in.mu_hat.allFinite() && in.tau_env_hat.allFinite() && std::isfinite(dt_s);
    if (!finite) {
      st.status_name = "non_finite_input";
      result = Status::kNotFinite;
    } else {
      ShootingNlp& nlp = *impl_->nlp;
      State6 x0;
      x0 << in.eta, in.nu;
      Vector3 target = in.eta_d;
      target.z() = in.eta.z() + dp::wrap_to_pi(in.eta_d.z() - in.eta.z());
      const Vector3 ff_now = in.mu_hat - in.tau_env_hat;
      // The feed-forward is held constant over the horizon. With first-order wave motion in the
      // state, mu_hat and the current term oscillate at the wave period with several times the
      // thrust limit (README: sway std 1.2 MN against a 300 kN limit in condition 1); over a
      // long horizon only its slow part is a prediction, so it is low-pass filtered here.
      const double tf = params_.feed_forward_time_constant_s;
      if (tf > 0.0 && impl_->have_ff && dt_s > 0.0) {
        impl_->ff_filtered += (dt_s / (tf + dt_s)) * (ff_now - impl_->ff_filtered);
      } else if (tf <= 0.0 || !impl_->have_ff) {
        impl_->ff_filtered = ff_now;
      }
      impl_->have_ff = true;
      // Disturbance observer (offset-free MPC): the force the model misses, from the one-step
      // prediction error of the velocity, M (nu - nu_pred) / dt, low-passed with time constant
      // T_d. Predicted with the measured (unfiltered) feed-forward of the last step, so the part
      // of the feed-forward filtered out above is not counted as a model error.
      const double td = params_.disturbance_time_constant_s;
      if (td > 0.0 && impl_->have_obs && dt_s > 0.0) {
        const Vector3 nu_pred =
            impl_->nu_prev +
            dt_s * impl_->model.nu_dot(impl_->nu_prev, impl_->u_prev + impl_->d_hat);
        const Vector3 residual = impl_->model.mass() * (in.nu - nu_pred) / dt_s;
        impl_->d_hat += (dt_s / (td + dt_s)) * residual;
      }
      const Vector3 ff = impl_->ff_filtered - impl_->d_hat;
      nlp.set_problem(x0, target, ff, impl_->tau_last, dt_s);
      // Initial inputs: the previous plan shifted by dt (piecewise-constant blocks), or zero
      // thrust (u = -ff) on a cold start.
      const std::size_t nb = nlp.blocks();
      std::vector<Vector3> v0(nb);
      const double h = params_.horizon_s / static_cast<double>(params_.intervals);
      const bool warm = params_.warm_start && impl_->have_prev;
      for (std::size_t b = 0; b < nb; ++b) {
        if (warm) {
          std::size_t j = b;
          if (nb > 1 && dt_s > 0.0) {
            const double t = static_cast<double>(b) * h + dt_s;
            j = std::min(nb - 1, static_cast<std::size_t>(std::floor(t / h + 1e-9)));
          }
          v0[b] = impl_->prev_v[j];
        } else {
          v0[b] = (-ff).cwiseQuotient(impl_->limits);
        }
      }
      nlp.set_initial_inputs(v0);
      st.warm_started = warm;
      const bool warm_mult = warm && params_.warm_start_multipliers;
      if (warm_mult) {
        nlp.set_multipliers_from_last();
      }
      auto& opts = *impl_->app->Options();
      opts.SetStringValue("warm_start_init_point", warm_mult ? "yes" : "no");
      const Ipopt::ApplicationReturnStatus s = impl_->app->OptimizeTNLP(impl_->nlp);
      st.ipopt_status = static_cast<int>(s);
      st.status_name = status_name(s);
      if (Ipopt::IsValid(impl_->app->Statistics())) {
        st.iterations = static_cast<int>(impl_->app->Statistics()->IterationCount());
      }
      st.objective = nlp.objective();
      const bool solved = s == Ipopt::Solve_Succeeded || s == Ipopt::Solved_To_Acceptable_Level;
      const Vector3 u = nlp.physical_input(0);
      const Vector3 tau = u + ff;
      if (!solved) {
        result = (s == Ipopt::Maximum_Iterations_Exceeded || s == Ipopt::Maximum_CpuTime_Exceeded)
                     ? Status::kTimeout
                     : Status::kNotFinite;
      } else if (!u.allFinite() || !std::isfinite(st.objective)) {
        st.status_name = "non_finite_result";
        result = Status::kNotFinite;
      } else {
        out.u_law = u;
        out.tau = tau.cwiseMax(-impl_->limits).cwiseMin(impl_->limits);
        for (std::size_t i = 0; i < kNu; ++i) {
          out.saturated = out.saturated || nlp.at_bound(i, 1e-6);
        }
        for (std::size_t b = 0; b < nb; ++b) {
          impl_->prev_v[b] = nlp.physical_input(b).cwiseQuotient(impl_->limits);
        }
        impl_->have_prev = true;
        plan_.resize(nb);
        for (std::size_t b = 0; b < nb; ++b) {
          plan_[b] = nlp.physical_input(b);
        }
        state_plan_.resize(nlp.intervals() + 1);
        for (std::size_t k = 0; k <= nlp.intervals(); ++k) {
          state_plan_[k] = nlp.physical_state(k);
        }
        st.ok = true;
      }
    }
  } catch (...) {
    st.status_name = "exception";
    result = Status::kNotFinite;
  }
  if (result != Status::kOk) {
    out = control::ControllerOutput{};
    impl_->have_prev = false;
    ++failures_;
  }
  impl_->tau_last = out.tau;
  if (in.nu.allFinite() && in.mu_hat.allFinite() && in.tau_env_hat.allFinite()) {
    impl_->nu_prev = in.nu;
    impl_->u_prev = out.tau - (in.mu_hat - in.tau_env_hat);  // the model input actually applied
    impl_->have_obs = true;
  }
  st.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  try {
    times_.push_back(st.solve_time_s);
    iterations_.push_back(st.iterations);
  } catch (...) {  // statistics only; the control result stands
  }
  last_ = std::move(st);
  return result;
}

IpoptSummary IpoptNmpc::summary() const {
  IpoptSummary s;
  s.steps = times_.size();
  s.failures = failures_;
  if (times_.empty()) {
    return s;
  }
  std::vector<double> t = times_;
  std::sort(t.begin(), t.end());
  auto pct = [&](double p) {
    const double pos = p * static_cast<double>(t.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(t.size() - 1, lo + 1);
    const double f = pos - static_cast<double>(lo);
    return t[lo] * (1.0 - f) + t[hi] * f;
  };
  s.median_solve_s = pct(0.5);
  s.p99_solve_s = pct(0.99);
  s.max_solve_s = t.back();
  double it = 0.0;
  for (const int i : iterations_) {
    it += i;
  }
  s.mean_iterations = it / static_cast<double>(iterations_.size());
  return s;
}

std::unique_ptr<IpoptNmpc> make_ipopt_controller(IpoptNmpcKind kind,
                                                 const control::ControlModel& model,
                                                 const control::NmpcParams& paper,
                                                 const control::ThrustLimits& limits) {
  const IpoptNmpcParams p =
      kind == IpoptNmpcKind::kPaperCost ? paper_cost_params(paper) : long_horizon_params(limits);
  return std::make_unique<IpoptNmpc>(model, p, limits);
}

std::unique_ptr<IpoptNmpc> make_ipopt_controller(const control::ControlModel& model,
                                                 const IpoptNmpcParams& params,
                                                 const control::ThrustLimits& limits) {
  return std::make_unique<IpoptNmpc>(model, params, limits);
}

}  // namespace dp::peer

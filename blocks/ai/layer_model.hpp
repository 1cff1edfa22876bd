// The generative model of one active inference layer (docs/design.md §4, thesis ch. 5)
// read from block parameters, its workspace, and the layer-level equations built
// from the primitives of generalized.hpp. Shared by the `layer` block and the
// small error/gradient blocks, which take the same parameter names for their part.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "blocks/ai/generalized.hpp"
#include "expr/expr.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace aidrive {

/// Highest embedding order supported (Friston's 6, thesis ch. 2.1).
inline constexpr int max_embedding_order = 6;

struct LayerModel {
  int n_x = 0, order = 0;
  int n_y = 0, n_v = 0, n_a = 0;  ///< 0 = the layer has no observations / causal states / actions
  double tau = 1.0;               ///< attractor time constant, f = (eta - mu_x)/tau (eq. 4.1)
  double kappa_x = 1.0, kappa_v = 1.0, kappa_a = 1.0;  ///< learning rates (eq. 2.13, 2.14, 5.4)
  double c = 1.0;                    ///< weight of the message from below (eq. 6.1)
  Eigen::MatrixXd G_y;               ///< n_y x n_x, g_y(mu_x) = G_y mu_x (eq. 2.10)
  Eigen::MatrixXd G_v;               ///< n_v x n_x, g_v(mu_x) = G_v mu_x (eq. 5.2)
  Eigen::MatrixXd dy_da;             ///< n_y x n_a forward model (eq. 2.16, 5.17)
  Eigen::MatrixXd dy_dv;             ///< n_y x n_v sign model (eq. 5.18); empty = omitted
  Eigen::VectorXd pi_x, pi_y, pi_v;  ///< diagonal precisions, full generalized length
  Eigen::VectorXd a_min, a_max;      ///< n_a action bounds
  Eigen::VectorXd mu_x0, mu_v0, a0;  ///< initial state (generalized for mu)
  double rate = 0.0;                 ///< Hz; 0 = continuous (CVODE), else forward Euler
  /// The layer feeds external causal_state blocks (thesis ch. 8): their dF_v/dmu_x~
  /// comes in on the input `causes` and is added to dF/dmu_x~ (eq. 5.5).
  bool external_causes = false;
  /// Nonlinear generative model (parameters f, g_y, g_v): expressions of mu (= mu_x^(0))
  /// and, for f, eta; null = the linear form above (tau, G_y, G_v). Used through
  /// their Jacobians at mu_x^(0) on the higher orders (docs/active_inference.md).
  std::shared_ptr<const expr::Program> f, g_y, g_v;

  int len(int n) const { return n * (order + 1); }  ///< generalized length
  bool has_dy_dv() const { return dy_dv.size() > 0; }
};

/// Reads a layer model from parameters (any subset of the names documented by
/// model_param_docs). Throws InputError naming the parameter on any mistake.
LayerModel parse_layer_model(const Params& p);

// Pieces of the parsing, for blocks that need only part of a model.
/// `n_x` and `order`, what every part rests on.
LayerModel parse_model_base(const Params& p);
/// The flow: `f` or `tau`, with pi_x from `pi_x`/`sigma_x` if `weighted`, else ones
/// (a block that gives the errors only).
void parse_flow(const Params& p, LayerModel& m, bool weighted);
/// The sensory map (`n_y` with `G_y`, `G_y_kinematics` or `g_y`) and, if it is given,
/// pi_y as parse_flow's pi_x; `required`: its absence is an error.
void parse_sensory(const Params& p, LayerModel& m, bool weighted, bool required);
/// The causal map (`n_v` with `G_v`, `G_v_kinematics` or `g_v`) and pi_v, as parse_sensory.
void parse_causal(const Params& p, LayerModel& m, bool weighted, bool required);
int parse_count(const Params& p, const std::string& name);  ///< integer >= 1
int parse_order(const Params& p);                           ///< `order`, 0..6
double parse_tau(const Params& p);                          ///< `tau` > 0, default 1
/// Diagonal of a precision from `pi_name` (precisions) or `sigma_name` (variances):
/// a number, a list of order+1 (per order) or of n*(order+1); default all ones.
Eigen::VectorXd parse_precision(const Params& p, const std::string& pi_name,
                                const std::string& sigma_name, int n, int order);
/// `n_name` with `G_name` (a matrix) or `G_name`_kinematics (kinematic_map helper with
/// r, b, alpha): the number of rows of G, or 0 when none of them is given. G defaults
/// to the identity when n = n_x.
int parse_mapping(const Params& p, const std::string& n_name, const std::string& G_name, int n_x,
                  Eigen::MatrixXd& G);
/// parse_mapping, or the expressions `expr_name` (g_y, g_v: of mu[i] and params:) into
/// `g` instead of a matrix; their count, or 0 when none of the parameters is given.
int parse_map(const Params& p, const std::string& n_name, const std::string& expr_name,
              const std::string& G_name, int n_x, Eigen::MatrixXd& G,
              std::shared_ptr<const expr::Program>& g);
/// The expressions `f` (n_x of them, of mu[i], eta[i] and params:), null when absent;
/// `tau` with f is an error.
std::shared_ptr<const expr::Program> parse_dynamics(const Params& p, int n_x);
/// Order 0 (n numbers, higher orders zero) or the whole generalized vector; zero if absent.
Eigen::VectorXd generalized_initial(const Params& p, const std::string& name, int n, int order);
/// `n_a` and `dy_da` (default identity when n_a = n_y): n_a, or 0 when neither is given.
int parse_forward_model(const Params& p, int n_y, Eigen::MatrixXd& dy_da);
/// A number for all n components or a list of n; `fallback` when absent.
Eigen::VectorXd per_component(const Params& p, const std::string& name, int n, double fallback);

/// BlockDoc entries for the named model parameters, in the given order.
std::vector<ParamDoc> model_param_docs(const std::vector<std::string>& names);

/// Errors, weighted errors and gradients of a layer, sized once from the model.
struct LayerWork {
  Eigen::VectorXd eps_x, xi_x, eps_y, xi_y, eps_v, xi_v;  ///< xi = Pi eps
  Eigen::VectorXd dF_dmu_x, dF_dmu_v, dF_da, up;
  /// The nonlinear model's evaluators, values at mu_x^(0) and Jacobians (set by
  /// layer_errors): J_f = [df/dmu | df/deta] (n_x x 2 n_x), J_gy = dg_y/dmu, J_gv = dg_v/dmu.
  std::optional<expr::Evaluator> f, g_y, g_v;
  Eigen::VectorXd f0, g_y0, g_v0;
  Eigen::MatrixXd J_f, J_gy, J_gv;
  explicit LayerWork(const LayerModel& m);
};

/// All prediction errors and their precision-weighted forms (eq. 2.2, 4.9, 5.2).
/// `mu_v` and `y` may be empty when the layer has no causal states / observations.
void layer_errors(const LayerModel& m, const gc::CRef& mu_x, const gc::CRef& mu_v,
                  const gc::CRef& eta, const gc::CRef& y, LayerWork& w);

// The three errors one at a time (each with its weighted form xi = Pi eps), for
// blocks that compute one part of a layer; linear or local-linear as the model says.
/// eps_x~ (eq. 2.3, 4.9) and xi_x from mu_x~ and eta (n_x); with f, leaves f0, J_f in `w`.
void state_errors(const LayerModel& m, const double* mu_x, const double* eta, LayerWork& w);
/// eps_y~ (eq. 2.2, 4.8) and xi_y from y~ and mu_x~; with g_y, leaves g_y0, J_gy in `w`.
void sensory_errors(const LayerModel& m, const double* mu_x, const double* y, LayerWork& w);
/// eps_v~ (eq. 5.2) and xi_v from mu_v~ and mu_x~; with g_v, leaves g_v0, J_gv in `w`.
void causal_errors(const LayerModel& m, const double* mu_x, const double* mu_v, LayerWork& w);
/// Only the values and Jacobians of the model's expressions at mu_x^(0) (and eta for f),
/// for the gradient blocks that take the errors as inputs. No-op for a linear model.
void model_jacobians(const LayerModel& m, const double* mu_x, const double* eta, LayerWork& w);

/// F_h = 1/2 sum_i [eps_y^T Pi_y eps_y + eps_x^T Pi_x eps_x + eps_v^T Pi_v eps_v] (eq. 5.1).
double layer_free_energy(const LayerModel& m, const LayerWork& w);

/// dF_h/dmu_x~ = (D + I/tau)^T Pi_x eps_x - (I⊗G_y)^T Pi_y eps_y - (I⊗G_v)^T Pi_v eps_v
/// (eq. 4.14, 5.5), from the weighted errors in `w`.
void layer_dF_dmu_x(const LayerModel& m, const LayerWork& w, gc::Ref out);

/// out -= (I⊗G_v)^T Pi_v eps_v~ (with g_v: its Jacobian J_gv): the eps_v part of
/// dF/dmu_x~ (eq. 5.5), from xi_v in `w`; what a causal_state block sends up.
void causal_dF_dmu_x(const LayerModel& m, const LayerWork& w, double* out);

/// dF_h/dmu_v~ + c dF_{h-1}/d eta_{h-1}: Pi_v eps_v (d eps_v/d mu_v = I), plus the
/// optional sign model (I⊗dy_dv)^T Pi_y eps_y (eq. 5.18), plus c times the message
/// from below on order 0 (eq. 5.4, 6.1).
void layer_dF_dmu_v(const LayerModel& m, const LayerWork& w, const gc::CRef& below, gc::Ref out);

/// dF_h/da = (dy/da)^T Pi_y^(0) eps_y^(0) (eq. 2.14, 4.15; order 0 only, ch. 9.1).
void layer_dF_da(const LayerModel& m, const LayerWork& w, gc::Ref out);

/// The message to the layer above, dF_h/d eta_h = -(1/tau) Pi_x^(0) eps_x^(0) (eq. 5.4).
void layer_up(const LayerModel& m, const LayerWork& w, gc::Ref out);

/// The belief and action flow, from the gradients in `w` (call the gradient
/// functions first): mu_x~' = D mu_x~ - kappa_x dF/dmu_x~ (eq. 2.13, 5.5),
/// mu_v~' = D mu_v~ - kappa_v (dF/dmu_v~ + c below) (eq. 6.1),
/// a' = -kappa_a dF/da (eq. 2.14), zeroed where a sits on a bound and would leave it.
void layer_flow(const LayerModel& m, const LayerWork& w, const gc::CRef& mu_x, const gc::CRef& mu_v,
                const gc::CRef& a, gc::Ref dmu_x, gc::Ref dmu_v, gc::Ref da);

/// Gradients and flow for state x = [mu_x~; mu_v~; a] from the errors already in `w`
/// (layer_errors at the same mu_x~, mu_v~, eta and y): the part of layer_rhs that
/// depends on `below`, for a caller that has just computed the errors for its outputs.
/// `causes` (n_x(p+1), or null) is added to dF/dmu_x~: the gradients dF_v/dmu_x~ of
/// the causal_state blocks the layer feeds (its input `causes`).
void layer_rhs_from_errors(const LayerModel& m, const gc::CRef& x, const gc::CRef& below,
                           LayerWork& w, gc::Ref dx, const double* causes = nullptr);

/// Everything at once: errors, gradients and flow for state x = [mu_x~; mu_v~; a].
void layer_rhs(const LayerModel& m, const gc::CRef& x, const gc::CRef& eta, const gc::CRef& y,
               const gc::CRef& below, LayerWork& w, gc::Ref dx, const double* causes = nullptr);

}  // namespace aidrive

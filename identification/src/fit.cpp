#include <chrono>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <fmt/format.h>

#include "filter_signal.hpp"
#include "hydroarc/identification/identification.hpp"
#include "hydroarc/plant/actuator_model.hpp"

namespace hydroarc {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kSignVelocityWn = 1000.0;  // rad/s
using detail::Filtered;
using detail::FilterSignal;

}  // namespace

FilteredRegression BuildRegression(const IdentificationRecord& r, const ModelParams& model, const ExcitationParams& ex) {
  const double min_duration = detail::MinimumRecordSeconds(ex.filter_wn_rad_s);
  if (r.q.size() < 10 || static_cast<double>(r.q.size()) * r.period_s < min_duration)
    throw std::runtime_error(fmt::format("record too short: {} samples ({:.3g} s); at least {:.3g} s are needed",
                                         r.q.size(), static_cast<double>(r.q.size()) * r.period_s, min_duration));
  const ActuatorModel m = ActuatorModel::FromModel(model);  // what the identifier knows of the geometry
  const std::size_t n = r.q.size();
  std::vector<double> eta(n), sign(n), ones(n, 1.0);
  const Filtered qf = FilterSignal(r.q, ex.filter_wn_rad_s, ex.filter_xi, r.period_s);
  // The argument of s(·) must be the velocity itself, not f·s·q: its lag (~28 ms at 50 rad/s)
  // would shift every sign change, and f would be applied to it twice. Offline, a zero-phase
  // estimate is at hand: a wide-band differentiator (1000 rad/s) run
  // forwards, then its output low-passed by the same filter backwards. Its magnitude barely
  // touches the excitation band, so the sign changes fall where the velocity's do.
  const Filtered wide = FilterSignal(r.q, kSignVelocityWn, ex.filter_xi, r.period_s);
  std::vector<double> reversed(wide.dx.rbegin(), wide.dx.rend());
  const Filtered back = FilterSignal(reversed, kSignVelocityWn, ex.filter_xi, r.period_s);
  for (std::size_t k = 0; k < n; ++k) {
    eta[k] = m.Lever(r.q[k]) * (r.p1[k] * m.A1 - r.p2[k] * m.A2);
    sign[k] = std::tanh(back.x[n - 1 - k] / ex.sign_smoothing_rad_s);
  }
  FilteredRegression reg;
  reg.qddot_f = qf.ddx;
  reg.qdot_f = qf.dx;
  reg.sign_f = FilterSignal(sign, ex.filter_wn_rad_s, ex.filter_xi, r.period_s).x;
  reg.eta_f = FilterSignal(eta, ex.filter_wn_rad_s, ex.filter_xi, r.period_s).x;
  reg.ones_f = ones;  // f(s)·1 with matched initial condition is 1
  reg.q_f = qf.x;
  reg.velocity.resize(n);
  for (std::size_t k = 0; k < n; ++k) reg.velocity[k] = back.x[n - 1 - k];
  reg.period_s = r.period_s;
  reg.filter_wn_rad_s = ex.filter_wn_rad_s;
  reg.filter_xi = ex.filter_xi;
  const std::size_t skip = detail::StartupSamples(ex.filter_wn_rad_s, ex.filter_xi, r.period_s);
  for (auto* v : {&reg.qddot_f, &reg.qdot_f, &reg.sign_f, &reg.eta_f, &reg.ones_f, &reg.q_f})
    v->erase(v->begin(), v->begin() + static_cast<std::ptrdiff_t>(std::min(skip, v->size())));
  reg.skip = skip;
  return reg;
}

std::vector<double> PreslidingColumn(const FilteredRegression& reg, double x_c) {
  if (x_c == 0) return reg.sign_f;
  const std::size_t n = reg.velocity.size();
  std::vector<double> w(n);
  double state = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double v = reg.velocity[k];
    const double target = v > 0 ? 1.0 : v < 0 ? -1.0 : state;
    // exact over one sample for a constant velocity: w relaxes to sgn(v) with the distance slid
    state = target + (state - target) * std::exp(-std::abs(v) * reg.period_s / x_c);
    w[k] = state;
  }
  std::vector<double> out = FilterSignal(w, reg.filter_wn_rad_s, reg.filter_xi, reg.period_s).x;
  out.erase(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(std::min(reg.skip, out.size())));
  return out;
}

namespace {

constexpr int kRigColumns = 5;
constexpr int kCoulombColumn = 2;

// Ψ with the Coulomb column given; the other columns are the record's.
Eigen::MatrixXd Regressors(const FilteredRegression& reg, const std::vector<double>& coulomb, int columns) {
  const Eigen::Index n = static_cast<Eigen::Index>(reg.eta_f.size());
  Eigen::MatrixXd psi(n, columns);
  for (Eigen::Index k = 0; k < n; ++k) {
    psi(k, 0) = reg.qddot_f[k];
    psi(k, 1) = reg.qdot_f[k];
    psi(k, kCoulombColumn) = coulomb[k];
    if (columns == kRigColumns) {
      psi(k, 3) = -reg.ones_f[k];
      psi(k, 4) = reg.q_f[k];
    }
  }
  return psi;
}

// The residual sum of squares of the kRig fit at one x_c, from the normal equations: only the
// Coulomb column changes with x_c, so the rest of ΨᵀΨ is formed once (PreslidingSearch).
class PreslidingSearch {
 public:
  explicit PreslidingSearch(const FilteredRegression& reg)
      : reg_(reg), psi_(Regressors(reg, reg.sign_f, kRigColumns)),
        eta_(Eigen::Map<const Eigen::VectorXd>(reg.eta_f.data(), static_cast<Eigen::Index>(reg.eta_f.size()))) {
    gram_ = psi_.transpose() * psi_;
    rhs_ = psi_.transpose() * eta_;
    eta2_ = eta_.squaredNorm();
  }
  double ResidualSquares(double x_c) {
    const std::vector<double> w = PreslidingColumn(reg_, x_c);
    const Eigen::Map<const Eigen::VectorXd> col(w.data(), static_cast<Eigen::Index>(w.size()));
    Eigen::Matrix<double, kRigColumns, kRigColumns> g = gram_;
    Eigen::Matrix<double, kRigColumns, 1> b = rhs_;
    for (int j = 0; j < kRigColumns; ++j)
      g(kCoulombColumn, j) = g(j, kCoulombColumn) = j == kCoulombColumn ? col.squaredNorm() : col.dot(psi_.col(j));
    b[kCoulombColumn] = col.dot(eta_);
    // Scaled to unit diagonal so that the solve sees the columns' condition, not their units.
    const Eigen::Matrix<double, kRigColumns, 1> d = g.diagonal().cwiseSqrt().cwiseInverse();
    const Eigen::Matrix<double, kRigColumns, kRigColumns> gs = d.asDiagonal() * g * d.asDiagonal();
    const Eigen::Matrix<double, kRigColumns, 1> theta = d.cwiseProduct(gs.ldlt().solve(d.cwiseProduct(b)));
    return eta2_ - b.dot(theta);
  }

 private:
  const FilteredRegression& reg_;
  Eigen::MatrixXd psi_;
  Eigen::Map<const Eigen::VectorXd> eta_;
  Eigen::Matrix<double, kRigColumns, kRigColumns> gram_;
  Eigen::Matrix<double, kRigColumns, 1> rhs_;
  double eta2_ = 0;
};

// The x_c of least residual over [1e-6, 1e-2] rad: a grid of half decades finds the basin
// (the residual is not convex in x_c far from it), golden section refines it to 1% in x_c.
// 0 if the static s(q̇) fits better still (a seal without pre-sliding, the model's own class).
double FindPreslidingDistance(const FilteredRegression& reg) {
  PreslidingSearch search(reg);
  auto cost = [&](double log_x) { return search.ResidualSquares(std::pow(10.0, log_x)); };
  constexpr double kLo = -6, kHi = -2, kStep = 0.5;
  double best = kLo, best_cost = cost(kLo);
  for (double lx = kLo + kStep; lx <= kHi + 1e-9; lx += kStep)
    if (const double c = cost(lx); c < best_cost) best = lx, best_cost = c;
  double a = std::max(kLo, best - kStep), b = std::min(kHi, best + kStep);
  const double ratio = (std::sqrt(5.0) - 1) / 2;
  double x1 = b - ratio * (b - a), x2 = a + ratio * (b - a), c1 = cost(x1), c2 = cost(x2);
  while (b - a > 0.004) {  // 0.004 decade = 1% in x_c
    if (c1 < c2) b = x2, x2 = x1, c2 = c1, x1 = b - ratio * (b - a), c1 = cost(x1);
    else a = x1, x1 = x2, c1 = c2, x2 = a + ratio * (b - a), c2 = cost(x2);
  }
  const double x_c = std::pow(10.0, (a + b) / 2);
  return search.ResidualSquares(0) < search.ResidualSquares(x_c) ? 0.0 : x_c;
}

}  // namespace

Estimate FitOls(const FilteredRegression& reg, Regressor columns) {
  const auto t0 = Clock::now();
  const bool rig = columns == Regressor::kRig;
  const Eigen::Index m = rig ? kRigColumns : 3;
  const char* columns_text = rig ? "[q̈_f, q̇_f, w(x_c)_f, -1, q_f]" : "[q̈_f, q̇_f, s(q̇)_f]";
  Estimate e;
  e.method = rig ? "filtered OLS + pre-sliding, D1n, k q" : "filtered OLS, the paper's 3 columns";
  const Eigen::Index n = static_cast<Eigen::Index>(reg.eta_f.size());
  // A column that is zero (no motion) would make the search meaningless: test before it.
  for (const std::vector<double>* c : {&reg.qddot_f, &reg.qdot_f})
    if (Eigen::Map<const Eigen::VectorXd>(c->data(), n).squaredNorm() <= 0)
      throw std::runtime_error(fmt::format("regressor rank-deficient: a column of {} is zero (no motion in the record)", columns_text));
  e.presliding_rad = rig ? FindPreslidingDistance(reg) : 0.0;
  const Eigen::MatrixXd psi = Regressors(reg, PreslidingColumn(reg, e.presliding_rad), static_cast<int>(m));
  const Eigen::Map<const Eigen::VectorXd> eta(reg.eta_f.data(), n);
  // Column scaling makes the condition number mean something (the columns have different
  // units); a rank test on the scaled matrix catches a record without excitation.
  const Eigen::VectorXd scale = psi.colwise().norm().transpose();
  if ((scale.array() <= 0).any())
    throw std::runtime_error(fmt::format("regressor rank-deficient: a column of {} is zero (no motion in the record)", columns_text));
  const Eigen::MatrixXd scaled = psi * scale.cwiseInverse().asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(scaled, Eigen::ComputeFullV);
  const Eigen::VectorXd sv = svd.singularValues();
  e.condition_number = sv[0] / sv[m - 1];
  if (!(sv[m - 1] > 1e-6 * sv[0]))
    throw std::runtime_error(fmt::format("regressor rank-deficient: condition number {:.3g} of {} "
                                         "(the record does not excite its terms independently)",
                                         e.condition_number, columns_text));
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(scaled);
  const Eigen::VectorXd theta = qr.solve(eta).cwiseQuotient(scale);
  const Eigen::VectorXd res = psi * theta - eta;
  const double sigma2 = res.squaredNorm() / static_cast<double>(n - m);
  // Cov = σ² (ΨᵀΨ)⁻¹, from the SVD of the scaled matrix: conditional on x_c, which is a
  // searched constant of the Coulomb column, not a column of its own.
  const Eigen::MatrixXd V = svd.matrixV();
  const Eigen::MatrixXd cov_scaled = V * sv.cwiseAbs2().cwiseInverse().asDiagonal() * V.transpose();
  const Eigen::VectorXd se = (sigma2 * cov_scaled.diagonal()).cwiseSqrt().cwiseQuotient(scale);
  e.J = theta[0];
  e.D = theta[1];
  e.f = theta[2];
  e.se_J = se[0];
  e.se_D = se[1];
  e.se_f = se[2];
  if (m == 5) {
    e.offset_Nm = theta[3];
    e.se_offset = se[3];
    e.spring_Nm_rad = theta[4];
    e.se_spring = se[4];
  }
  e.residual_rms_Nm = std::sqrt(res.squaredNorm() / static_cast<double>(n));
  e.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  // A well-conditioned regressor can still be one the record does not excite: an arm at rest
  // or creeping at one speed gives a fit of noise. Refuse what is not physical or not
  // resolved (a standard error above a third of the value).
  const double values[3] = {e.J, e.D, e.f}, errors[3] = {e.se_J, e.se_D, e.se_f};
  const char* names[3] = {"J", "D_f", "f"};
  for (int i = 0; i < 3; ++i) {
    if (!(values[i] > 0))
      throw std::runtime_error(fmt::format("estimates not physical ({} = {:.4g}; J = {:.4g}, D_f = {:.4g}, f = {:.4g}): the "
                                           "record does not excite the joint's dynamics, or the columns miss a load it "
                                           "carries",
                                           names[i], values[i], e.J, e.D, e.f));
    if (!(errors[i] < values[i] / 3))
      throw std::runtime_error(fmt::format("estimate not resolved: {} = {:.4g} ± {:.4g} (the record does not separate it)",
                                           names[i], values[i], errors[i]));
  }
  return e;
}

namespace {

// One sample of the filtered equation J q̈_f + D q̇_f + f w_f - D1n + k q_f - η_f.
struct FilteredEquationResidual {
  FilteredEquationResidual(double qdd, double qd, double s, double one, double q, double eta)
      : qdd_(qdd), qd_(qd), s_(s), one_(one), q_(q), eta_(eta) {}
  template <class T> bool operator()(const T* const p, T* residual) const {
    residual[0] = p[0] * qdd_ + p[1] * qd_ + p[2] * s_ - p[3] * one_ + p[4] * q_ - eta_;
    return true;
  }
  const double qdd_, qd_, s_, one_, q_, eta_;
};

}  // namespace

Estimate FitCeres(const FilteredRegression& reg, const Estimate& start) {
  const auto t0 = Clock::now();
  double p[5] = {start.J, start.D, start.f, start.offset_Nm, start.spring_Nm_rad};
  ceres::Problem problem;
  // Huber width: three times the OLS residual level, so only outliers are down-weighted.
  const double delta = 3.0 * std::max(start.residual_rms_Nm, 1e-9);
  const std::size_t n = reg.eta_f.size();
  const std::vector<double> coulomb = PreslidingColumn(reg, start.presliding_rad);
  for (std::size_t k = 0; k < n; ++k)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<FilteredEquationResidual, 1, 5>(
                                 new FilteredEquationResidual(reg.qddot_f[k], reg.qdot_f[k], coulomb[k],
                                                              reg.ones_f[k], reg.q_f[k], reg.eta_f[k])),
                             new ceres::HuberLoss(delta), p);
  for (int i = 0; i < 3; ++i) problem.SetParameterLowerBound(p, i, 1e-9);  // J, D_f, f > 0
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.num_threads = 1;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-12;
  options.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable())
    throw std::runtime_error("Ceres fit failed: " + summary.message);

  Estimate e;
  e.method = "Ceres (Huber, bounds, the default's columns)";
  e.presliding_rad = start.presliding_rad;
  e.J = p[0];
  e.D = p[1];
  e.f = p[2];
  e.offset_Nm = p[3];
  e.spring_Nm_rad = p[4];
  e.termination = fmt::format("{} after {} iterations", ceres::TerminationTypeToString(summary.termination_type),
                              summary.iterations.size());
  double ss = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = p[0] * reg.qddot_f[k] + p[1] * reg.qdot_f[k] + p[2] * coulomb[k] - p[3] * reg.ones_f[k] +
                     p[4] * reg.q_f[k] - reg.eta_f[k];
    ss += r * r;
  }
  e.residual_rms_Nm = std::sqrt(ss / static_cast<double>(n));
  // Ceres' covariance assumes unit residual variance: scale by the residual variance.
  ceres::Covariance::Options copt;
  ceres::Covariance cov(copt);
  std::vector<std::pair<const double*, const double*>> blocks{{p, p}};
  if (cov.Compute(blocks, &problem)) {
    double c[25];
    cov.GetCovarianceBlock(p, p, c);
    const double sigma2 = ss / static_cast<double>(n - 5);
    e.se_J = std::sqrt(sigma2 * c[0]);
    e.se_D = std::sqrt(sigma2 * c[6]);
    e.se_f = std::sqrt(sigma2 * c[12]);
    e.se_offset = std::sqrt(sigma2 * c[18]);
    e.se_spring = std::sqrt(sigma2 * c[24]);
  }
  e.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return e;
}

std::array<double, 7> SeedTheta(const Estimate& e, double bulk_modulus) {
  return {1.0 / e.J, e.D / e.J, e.f / e.J, e.offset_Nm / e.J, bulk_modulus, 0.0, 0.0};
}

}  // namespace hydroarc

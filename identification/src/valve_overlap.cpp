#include "hydroarc/identification/valve_overlap.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "filter_signal.hpp"

namespace hydroarc {

namespace {

using detail::FilterSignal;

// The spool as the data sheet's second-order model, driven by the D/A's held command: x_s (V)
// at each sample instant kT from u[0..k-1], discretised exactly (zero-order hold), so that
// x_s[k] stands beside the pressures and the angle sampled at kT.
std::vector<double> NominalSpool(const std::vector<double>& u, double wn, double zeta, double T) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  M(0, 1) = 1.0;
  M(1, 0) = -wn * wn;
  M(1, 1) = -2.0 * zeta * wn;
  M(1, 2) = wn * wn;
  const Eigen::Matrix3d E = (M * T).exp();
  const Eigen::Matrix2d Ad = E.topLeftCorner<2, 2>();
  const Eigen::Vector2d Bd = E.topRightCorner<2, 1>();
  std::vector<double> x(u.size());
  Eigen::Vector2d s(u.front(), 0.0);  // at rest at the first command, as the run starts
  for (std::size_t k = 0; k < u.size(); ++k) {
    x[k] = s[0];
    s = Ad * s + Bd * u[k];
  }
  return x;
}

// Column order of the regression: the four edges' scales, the four edges' scale × edge, the
// chambers' 1/βe and the leakage.
enum Column { kPA, kAT, kBT, kPB, kPAe, kATe, kBTe, kPBe, kBeta1, kBeta2, kLeak, kColumns };
constexpr const char* kColumnNames[kColumns] = {"s_PA", "s_AT", "s_BT", "s_PB", "s_PA e+", "s_AT e-", "s_BT e+",
                                                "s_PB e-", "1/βe1", "1/βe2", "C_l"};
// An edge further than this from null (fraction of the travel) is no zero-lap spool's, nor a
// lapped one's a dead-band inverse could serve: the fit is then refused, not handed on.
constexpr double kMaxEdge = 0.1;

}  // namespace

ValveOverlapEstimate FitValveOverlap(const IdentificationRecord& r, const ModelParams& model,
                                     const ExcitationParams& ex) {
  const double min_duration = detail::MinimumRecordSeconds(ex.filter_wn_rad_s);
  const std::size_t n = r.q.size();
  if (n < 10 || static_cast<double>(n) * r.period_s < min_duration)
    throw std::runtime_error(fmt::format("valve fit: record too short: {} samples; at least {:.3g} s are needed", n,
                                         min_duration));
  const ActuatorModel m = ActuatorModel::FromModel(model);
  const double U = model.command_limit_V, T = r.period_s;
  const std::vector<double> spool =
      NominalSpool(r.u, 2.0 * std::numbers::pi * model.valve_natural_frequency_Hz, model.valve_damping_ratio, T);

  // The unfiltered columns (rows of chamber 1, then chamber 2) and the signals to differentiate.
  std::vector<std::vector<double>> raw(2 * kColumns, std::vector<double>(n, 0.0));
  std::vector<double> length(n), V1(n), V2(n), dp(n);
  std::size_t positive = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const ActuatorModel::Kinematics kin = m.KinematicsAt(r.q[k]);
    length[k] = kin.length;
    V1[k] = kin.V1;
    V2[k] = kin.V2;
    dp[k] = r.p1[k] - r.p2[k];
    const double root_ps1 = std::sqrt(std::max(m.ps - r.p1[k], 0.0)), root_1r = std::sqrt(std::max(r.p1[k] - m.pr, 0.0));
    const double root_2r = std::sqrt(std::max(r.p2[k] - m.pr, 0.0)), root_ps2 = std::sqrt(std::max(m.ps - r.p2[k], 0.0));
    const double xs = spool[k];
    if (xs > 0) {
      ++positive;
      raw[kPA][k] = m.kv * xs * root_ps1;
      raw[kPAe][k] = -m.kv * U * root_ps1;
      raw[kColumns + kBT][k] = m.kv * xs * root_2r;
      raw[kColumns + kBTe][k] = -m.kv * U * root_2r;
    } else {
      raw[kAT][k] = m.kv * xs * root_1r;
      raw[kATe][k] = m.kv * U * root_1r;
      raw[kColumns + kPB][k] = m.kv * xs * root_ps2;
      raw[kColumns + kPBe][k] = m.kv * U * root_ps2;
    }
    raw[kLeak][k] = raw[kColumns + kLeak][k] = -dp[k];
  }
  if (positive < n / 20 || n - positive < n / 20)
    throw std::runtime_error(fmt::format("valve fit: the spool spent {} of {} samples on the positive side: both sides "
                                         "must be metered to find both edges", positive, n));

  const auto filtered = [&](const std::vector<double>& v) { return FilterSignal(v, ex.filter_wn_rad_s, ex.filter_xi, T); };
  const auto length_f = filtered(length), p1_f = filtered(r.p1), p2_f = filtered(r.p2);
  const std::size_t skip = detail::StartupSamples(ex.filter_wn_rad_s, ex.filter_xi, T);
  if (skip >= n) throw std::runtime_error("valve fit: record shorter than the filter's start-up");
  const std::size_t rows = n - skip;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(2 * rows), kColumns);
  Eigen::VectorXd y(static_cast<Eigen::Index>(2 * rows));
  for (int chamber = 0; chamber < 2; ++chamber)
    for (int c = 0; c < kColumns; ++c) {
      if (c == kBeta1 || c == kBeta2) continue;
      const std::vector<double>& column = raw[static_cast<std::size_t>(chamber * kColumns + c)];
      if (std::all_of(column.begin(), column.end(), [](double v) { return v == 0.0; })) continue;
      const std::vector<double> f = filtered(column).x;
      for (std::size_t k = skip; k < n; ++k) A(static_cast<Eigen::Index>(chamber * rows + k - skip), c) = f[k];
    }
  for (std::size_t k = skip; k < n; ++k) {
    const auto i = static_cast<Eigen::Index>(k - skip);
    // f(s)·(V ṗ) taken as V · (f s p): V moves slowly against the filter's 50 rad/s.
    A(i, kBeta1) = -V1[k] * p1_f.dx[k];
    A(static_cast<Eigen::Index>(rows) + i, kBeta2) = V2[k] * p2_f.dx[k];
    y(i) = m.A1 * length_f.dx[k];
    y(static_cast<Eigen::Index>(rows) + i) = m.A2 * length_f.dx[k];
  }
  const Eigen::VectorXd scale = A.colwise().norm().transpose();
  for (int c = 0; c < kColumns; ++c)
    if (!(scale[c] > 0))
      throw std::runtime_error(fmt::format("valve fit: the regressor's column {} is empty", kColumnNames[c]));
  const Eigen::MatrixXd As = A * scale.cwiseInverse().asDiagonal();
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(As);
  if (qr.rank() < kColumns)
    throw std::runtime_error(fmt::format("valve fit: regressor rank-deficient (rank {} of {})", qr.rank(), kColumns));
  const Eigen::VectorXd theta = qr.solve(y).cwiseQuotient(scale);

  ValveOverlapEstimate e;
  for (int c = kPA; c <= kPB; ++c) {
    if (!(theta[c] > 0))
      throw std::runtime_error(
          fmt::format("valve fit: the edge scale {} came out {:.3g} (not physical)", kColumnNames[c], theta[c]));
    e.edge_scale[c] = theta[c];
  }
  e.edge_plus = 0.5 * (theta[kPAe] / theta[kPA] + theta[kBTe] / theta[kBT]);
  e.edge_minus = 0.5 * (theta[kATe] / theta[kAT] + theta[kPBe] / theta[kPB]);
  if (!(std::abs(e.edge_plus) <= kMaxEdge && std::abs(e.edge_minus) <= kMaxEdge))
    throw std::runtime_error(fmt::format("valve fit: edges e+ = {:.3g}, e- = {:.3g} of the travel, beyond the ±{} of a "
                                         "spool a dead-band inverse can serve", e.edge_plus, e.edge_minus, kMaxEdge));
  e.overlap = 0.5 * (e.edge_plus + e.edge_minus);
  e.null_offset = 0.5 * (e.edge_minus - e.edge_plus);
  e.bulk_modulus_Pa[0] = 1.0 / theta[kBeta1];
  e.bulk_modulus_Pa[1] = 1.0 / theta[kBeta2];
  e.leakage_m3_s_Pa = theta[kLeak];
  e.residual_rms_m3_s = std::sqrt((A * theta - y).squaredNorm() / static_cast<double>(2 * rows));
  e.samples = rows;
  return e;
}

}  // namespace hydroarc

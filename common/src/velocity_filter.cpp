#include "hydroarc/common/velocity_filter.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

namespace hydroarc {

namespace {

// A zero, negative or non-finite argument gives a filter that returns NaN or grows without
// bound on every sample: refused here, for the controllers' configs and Python's callers alike.
void RequirePositive(const char* name, double value) {
  if (std::isfinite(value) && value > 0) return;
  std::ostringstream s;
  s << "VelocityFilter: " << name << " = " << value << " must be a positive finite number";
  throw std::invalid_argument(s.str());
}

}  // namespace

VelocityFilter::VelocityFilter(double wn, double xi, double T) : period_(T) {
  RequirePositive("wn_rad_s", wn);
  RequirePositive("xi", xi);
  RequirePositive("period_s", T);
  // First-order-hold discretisation: with the input u(t) = u_k + s (t - t_k) and the states
  // [x, u, s], expm([[A, B, 0], [0, 0, 1], [0, 0, 0]] T) = [[Ad, B0, B1], [0, 1, T], [0, 0, 1]].
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  M(0, 1) = 1.0;
  M(1, 0) = -wn * wn;
  M(1, 1) = -2.0 * xi * wn;
  M(1, 2) = wn * wn;
  M(2, 3) = 1.0;
  const Eigen::Matrix4d E = (M * T).exp();
  if (!E.allFinite()) {  // each argument finite, their products not (wn^2 T past a double's range)
    std::ostringstream s;
    s << "VelocityFilter: wn_rad_s = " << wn << ", xi = " << xi << ", period_s = " << T
      << " give a discretisation that is not finite";
    throw std::invalid_argument(s.str());
  }
  Ad_ = E.topLeftCorner<2, 2>();
  B0_ = E.block<2, 1>(0, 2);
  B1_ = E.block<2, 1>(0, 3);
}

void VelocityFilter::Reset(double q) {
  x_ << q, 0.0;
  q_prev_ = q;
}

double VelocityFilter::Update(double q) {
  x_ = Ad_ * x_ + B0_ * q_prev_ + B1_ * ((q - q_prev_) / period_);
  q_prev_ = q;
  return x_[1];
}

}  // namespace hydroarc

#pragma once
// The paper's online differentiator: the state-variable filter
//   x1' = x2,  x2' = wn^2 (q - x1) - 2 xi wn x2,
// i.e. q̇_est = wn^2 s / (s^2 + 2 xi wn s + wn^2) q, discretised exactly for an input that is
// linear between samples (first-order hold; matrix exponential of the augmented system).
// A zero-order hold would see the sampled angle as a staircase and bias the velocity of a
// ramp by ~0.75% at 1 kHz; with the first-order hold a ramp's slope is recovered exactly.

#include <Eigen/Core>

namespace hydroarc {

class VelocityFilter {
 public:
  /// Throws std::invalid_argument, naming the argument, unless all three are positive and finite
  /// (and their discretisation is).
  VelocityFilter(double wn_rad_s, double xi, double period_s);

  /// Start at rest at q (no startup transient).
  void Reset(double q);
  /// Feed one sample; returns the velocity estimate, rad/s.
  double Update(double q);

  double position() const { return x_[0]; }
  double velocity() const { return x_[1]; }

 private:
  Eigen::Matrix2d Ad_;
  Eigen::Vector2d B0_;  ///< weight of the previous sample
  Eigen::Vector2d B1_;  ///< weight of the slope (q_k - q_{k-1}) / T
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  double q_prev_ = 0;
  double period_;
};

}  // namespace hydroarc

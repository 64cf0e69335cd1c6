#include "hydroarc/plant/components/friction.hpp"

#include <algorithm>

namespace hydroarc {

Friction::Friction(const FrictionParams& f, const FrictionMemoryParams& m, double coulomb_Nm)
    : f_(f),
      m_(m),
      Fc_(coulomb_Nm),
      Fs_inf_((m.enabled ? m.stiction_ratio : f.stiction_ratio) * coulomb_Nm),
      inv_memory_distance_(1.0 / m.memory_distance_rad),
      lugre_(f.model != "static"),
      memory_(m.enabled) {}

Friction::Result Friction::Evaluate(double v, double z, double age) const {
  const double sliding = SlidingTorque(v, age);  // N m; g(v) = sliding / σ0
  Result r;
  if (lugre_) {
    // Without dry friction (F_c = 0) there are no bristles to deflect: LuGre is viscous only.
    r.zdot = Fc_ > 0.0 ? v - std::abs(v) * z * f_.bristle_stiffness_Nm_rad / sliding : 0.0;
    const double vd = v / f_.bristle_damping_velocity_rad_s;
    r.torque = f_.bristle_stiffness_Nm_rad * z + f_.bristle_damping_Nms_rad * Gauss(vd) * r.zdot + f_.viscous_Nms_rad * v;
  } else {
    r.torque = sliding * std::tanh(v / f_.static_regularisation_rad_s) + f_.viscous_Nms_rad * v;
  }
  // The contact renews only where it slides: v − ż, the speed less the bristles' elastic
  // (pre-sliding) deflection rate (for the static model, v itself).
  if (memory_) r.age_dot = 1.0 - std::abs(v - r.zdot) * age * inv_memory_distance_;
  return r;
}

Friction::StiffRates Friction::StiffnessBound(double v, double z, double age, double inv_inertia, double period_s) const {
  // The bristles' own rate a(v) is integrated exactly (SampledPlant::Rk4); what RK4 sees is
  // its change within a step, |a(v) - a(v0)| <= σ0 |Δv| / F_c (the end of each interval is
  // checked). The age relaxes at |v − ż|/D_c (RK4). Friction also damps the speed, |∂q̈/∂q̇|:
  // LuGre's σ1 ż through |∂ż/∂v| <= 1 + σ0 |z| / F_c plus σ2; the static model's tanh,
  // F_s / v_reg + σ2 at v = 0. With memory the breakaway is the one the contact can reach
  // within the period (≤ 1 ms older): in motion the age is small and the bound with it.
  constexpr double kSpeedChange_rad_s = 0.05;
  const double Fs = memory_ ? Breakaway(age + period_s) : Fs_inf_;
  // |z| is what the bristle can reach within the period (it grows at most at 2|v|), never
  // beyond F_s/σ0, unless it is already there (a bristle bent at a long rest's breakaway
  // while the contact has since renewed relaxes towards F_s/σ0, it does not jump).
  const double sz = std::abs(z) * f_.bristle_stiffness_Nm_rad;
  const double z_reach =
      std::min(sz + 2.0 * (std::abs(v) + kSpeedChange_rad_s) * period_s * f_.bristle_stiffness_Nm_rad, std::max(Fs, sz));
  const double ratio = z_reach / std::max(Fc_, 1e-300);
  StiffRates r;
  if (!lugre_) {
    r.damping = (Fs_inf_ / f_.static_regularisation_rad_s + f_.viscous_Nms_rad) * inv_inertia;
  } else if (Fc_ > 0) {
    // σ1's weight e^{-(v/v_d)²} is below 2e-16 beyond 6 v_d: a step that cannot reach that
    // band within the period is not damped by it.
    const bool bristle_damping = std::abs(v) <= 6.0 * f_.bristle_damping_velocity_rad_s + kSpeedChange_rad_s;
    r.relaxation = f_.bristle_stiffness_Nm_rad * kSpeedChange_rad_s / Fc_;
    r.damping = ((bristle_damping ? f_.bristle_damping_Nms_rad * (1.0 + ratio) : 0.0) + f_.viscous_Nms_rad) * inv_inertia;
  }
  // |v − ż| = a(v)|z| <= |v| F_s/F_c: the age's relaxation rate.
  if (memory_)
    r.relaxation = std::max(r.relaxation, (std::abs(v) + kSpeedChange_rad_s) * (Fs_inf_ / std::max(Fc_, 1e-300)) *
                                              inv_memory_distance_);
  return r;
}

}  // namespace hydroarc

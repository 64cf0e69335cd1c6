#pragma once
// The actuator as the paper models it, (2)-(5): mounting geometry x_L(q), its lever
// x'(q) = dx_L/dq and x''(q), cylinder areas and chamber volumes, and the nominal valve
// flow law. Both the emulated plant and the model-based controllers use it: this is the
// part the paper calls "computable with precision". Templated on the scalar so that tests
// (and anyone) can differentiate it with ceres::Jet.

#include <cmath>

#include "hydroarc/plant/params.hpp"

namespace hydroarc {

struct ActuatorModel {
  double a = 0;       ///< m, base arm of the mounting triangle
  double b = 0;       ///< m, link arm
  double phi0 = 0;    ///< rad, angle between the arms at q = 0
  double L0 = 0;      ///< m, cylinder length x_L at zero piston travel (fully retracted)
  double stroke = 0;  ///< m
  double A1 = 0;      ///< m^2, head-side area
  double A2 = 0;      ///< m^2, rod-side (annulus) area
  double Vh1 = 0;     ///< m^3, head-side dead volume (hose), the paper's Ap l1p
  double Vh2 = 0;     ///< m^3, rod-side volume at zero travel, Ap l2p + x_max A2
  double kv = 0;      ///< m^3/(s V sqrt(Pa)), nominal edge flow gain: Q = kv U sqrt(dp)
  double ps = 0;      ///< Pa, nominal supply pressure
  double pr = 0;      ///< Pa, nominal return pressure

  static ActuatorModel FromParams(const PlantParams& p);

  /// x_L(q) = sqrt(a^2 + b^2 - 2 a b cos(phi0 + q)), m.
  template <class T> T CylinderLength(const T& q) const {
    using std::cos, std::sqrt;
    return sqrt(a * a + b * b - 2.0 * a * b * cos(phi0 + q));
  }
  /// x' = dx_L/dq = a b sin(phi0 + q) / x_L, m/rad.
  template <class T> T Lever(const T& q) const {
    using std::sin;
    return a * b * sin(phi0 + q) / CylinderLength(q);
  }
  /// x'' = d^2x_L/dq^2 = (a b cos(phi0 + q) - x'^2) / x_L, m/rad^2.
  template <class T> T LeverDerivative(const T& q) const {
    using std::cos;
    const T xp = Lever(q);
    return (a * b * cos(phi0 + q) - xp * xp) / CylinderLength(q);
  }
  /// Piston travel from the retracted end, m.
  template <class T> T Travel(const T& q) const { return CylinderLength(q) - L0; }
  template <class T> T V1(const T& q) const { return Vh1 + A1 * Travel(q); }
  template <class T> T V2(const T& q) const { return Vh2 - A2 * Travel(q); }

  /// The paper's A/x'q̇ factor: A1^2/V1 + A2^2/V2, m (times x' q̇ it is the flow A of (7)).
  template <class T> T StiffnessFactor(const T& q) const {
    return A1 * A1 / V1(q) + A2 * A2 / V2(q);
  }

  /// Everything that depends on q alone, from one sincos and one square root: what the
  /// templated functions above give one by one (a test checks they agree).
  struct Kinematics {
    double length;     ///< x_L, m
    double lever;      ///< x', m/rad
    double lever_rate; ///< x'', m/rad^2
    double travel;     ///< x, m
    double V1, V2;     ///< m^3
  };
  Kinematics KinematicsAt(double q) const { return KinematicsAt(AngleAt(q)); }

  /// The triangle's angle φ0 + q as cos and sin: what the geometry needs of q.
  struct Angle {
    double q;     ///< rad, joint angle
    double c, s;  ///< cos(φ0 + q), sin(φ0 + q)
  };
  Angle AngleAt(double q) const { return {q, std::cos(phi0 + q), std::sin(phi0 + q)}; }
  /// The same at q from a nearby angle, without a sincos: the addition theorem with the
  /// Taylor series of cos and sin of the difference, which is exact to rounding for
  /// |q - near.q| ≤ 0.01 rad (first term left out: 3e-22); farther away, AngleAt(q).
  /// An RK4 step's stages lie within h |q̇| of its start.
  Angle AngleNear(double q, const Angle& near) const {
    const double d = q - near.q, d2 = d * d;
    if (!(std::abs(d) <= 0.01)) return AngleAt(q);
    const double sin_d = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)));
    const double cos_d = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0)));
    return {q, near.c * cos_d - near.s * sin_d, near.s * cos_d + near.c * sin_d};
  }
  Kinematics KinematicsAt(const Angle& angle) const {
    const double c = angle.c, s = angle.s;
    const double L = std::sqrt(a * a + b * b - 2.0 * a * b * c);
    const double xp = a * b * s / L;
    const double x = L - L0;
    return {L, xp, (a * b * c - xp * xp) / L, x, Vh1 + A1 * x, Vh2 - A2 * x};
  }

  /// The bracket of (5) and (26): Q_L = U * ValveFlowGain(...), m^2/(s V).
  /// The branch of dp is chosen by the sign of the command (or of the wanted flow).
  double ValveFlowGain(const Kinematics& k, double p1, double p2, double ps_meas, bool positive) const;
};

}  // namespace hydroarc

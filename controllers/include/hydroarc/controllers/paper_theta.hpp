#pragma once
// The paper's nominal parameters of the swing joint in ARC's parametrisation (8)
// (../shared/paper/EQUATIONS.md): θ = [1/J, D_f/J, f/J, D1n/J, βe, βe D21n, βe D22n], with
// J = 0.8 kg m^2, D_f = 55 N m s/rad, f = 9 N m and βe = 1.5 GPa. One source for every law
// that starts from the nominal model before (or without) the identification; the
// identification replaces them where it runs.

#include <array>

namespace hydroarc {

/// 1/(kg m^2), 1/s, rad/s^2, rad/s^2, Pa, Pa/s, Pa/s
inline constexpr std::array<double, 7> kPaperTheta{1.25, 68.75, 11.25, 0.0, 1.5e9, 0.0, 0.0};

}  // namespace hydroarc

#include "hydroarc/plant/components/supply.hpp"

#include <algorithm>
#include <cmath>

namespace hydroarc {

Supply::Supply(const SupplyParams& s, const FluidParams& f)
    : s_(s),
      set_(f.supply_pressure_Pa),
      crack_(f.supply_pressure_Pa - s.relief_override_Pa),
      relief_conductance_(s.pump_flow_m3_s / s.relief_override_Pa),
      inv_n_(1.0 / s.polytropic_index) {
  line_over_beta0_ = s.line_volume_m3 / f.bulk_modulus_Pa;
  if (!s.enabled || s.accumulator_volume_m3 <= 0) return;
  // The accumulator's dV/dp = V0 (p0/p)^(1/n) / (n p) ∝ p^-b, b = 1 + 1/n, from the precharge
  // to twice the set pressure (the relief keeps ps below the set). Cubic Hermite on exact
  // values and slopes errs by (h/p)^4 b(b+1)(b+2)(b+3)/384 relative: < 2e-14 at h = p0/2000.
  table_lo_ = s.precharge_Pa;
  const double hi = std::max(2.0 * f.supply_pressure_Pa, 1.5 * s.precharge_Pa);
  table_step_ = 5e-4 * s.precharge_Pa;
  inv_table_step_ = 1.0 / table_step_;
  const double nodes = std::ceil((hi - table_lo_) / table_step_) + 1;
  // A low precharge under a high set pressure would take millions of nodes: the exact formula then.
  constexpr double kMaxNodes = 50000;  // 0.8 MB
  if (nodes > kMaxNodes) return;
  const int n = static_cast<int>(nodes);
  table_.resize(2 * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double p = table_lo_ + i * table_step_, c = AccumulatorCompliance(p);
    table_[2 * static_cast<std::size_t>(i)] = c;
    table_[2 * static_cast<std::size_t>(i) + 1] = -(1.0 + inv_n_) * c / p * table_step_;  // dc/dp over one step
  }
}

double Supply::AccumulatorCompliance(double ps) const {
  return s_.accumulator_volume_m3 * std::pow(s_.precharge_Pa / ps, inv_n_) * inv_n_ / ps;
}

double Supply::TabulatedAccumulatorCompliance(double ps) const {
  const double x = (ps - table_lo_) * inv_table_step_;
  if (!(x >= 0) || x >= static_cast<double>(table_.size() / 2) - 1.0) return AccumulatorCompliance(ps);
  const auto i = static_cast<std::size_t>(x);
  const double t = x - static_cast<double>(i);
  const double c0 = table_[2 * i], m0 = table_[2 * i + 1], c1 = table_[2 * i + 2], m1 = table_[2 * i + 3];
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * c0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * c1 + (t3 - t2) * m1;
}

double Supply::AccumulatorOil(double ps) const {
  if (s_.accumulator_volume_m3 <= 0 || ps <= s_.precharge_Pa) return 0.0;
  return s_.accumulator_volume_m3 * (1.0 - std::pow(s_.precharge_Pa / ps, inv_n_));
}

double Supply::Compliance(double ps, const Oil& oil) const {
  const double p = std::max(ps, 1e3);  // a vacuum-soft line stays finite
  // Above ~38 cavitation knees β(p) is β0 to the last bit: the quotient is a constant then.
  double c = oil.Saturated(p) ? line_over_beta0_ : s_.line_volume_m3 / std::max(oil.BulkModulus(p), 1e-3 * oil.beta0());
  if (s_.accumulator_volume_m3 > 0 && p > s_.precharge_Pa) c += TabulatedAccumulatorCompliance(p);
  return c;
}

double Supply::StiffnessBound(double ps, double valve_conductance, const Oil& oil) const {
  // The smallest compliance ps can meet within a period: the accumulator's falls with ps; if
  // ps may drop below the precharge, only the line's is left.
  constexpr double kMargin_Pa = 10e5;
  const double c = ps - kMargin_Pa > s_.precharge_Pa ? Compliance(ps + kMargin_Pa, oil)
                                                     : Compliance(std::min(ps, s_.precharge_Pa), oil);
  return (relief_conductance_ + valve_conductance) / c;
}

}  // namespace hydroarc

#include "hydroarc/plant/components/supply.hpp"

#include <algorithm>
#include <cmath>

namespace hydroarc {

Supply::Supply(const SupplyParams& s, const FluidParams& f)
    : s_(s),
      set_(f.supply_pressure_Pa),
      crack_(f.supply_pressure_Pa - s.relief_override_Pa),
      relief_conductance_(s.pump_flow_m3_s / s.relief_override_Pa),
      inv_n_(1.0 / s.polytropic_index) {}

double Supply::AccumulatorOil(double ps) const {
  if (s_.accumulator_volume_m3 <= 0 || ps <= s_.precharge_Pa) return 0.0;
  return s_.accumulator_volume_m3 * (1.0 - std::pow(s_.precharge_Pa / ps, inv_n_));
}

double Supply::Compliance(double ps, const Oil& oil) const {
  const double p = std::max(ps, 1e3);  // a vacuum-soft line stays finite
  double c = s_.line_volume_m3 / std::max(oil.BulkModulus(p), 1e-3 * oil.beta0());
  if (s_.accumulator_volume_m3 > 0 && p > s_.precharge_Pa)
    c += s_.accumulator_volume_m3 * std::pow(s_.precharge_Pa / p, inv_n_) * inv_n_ / p;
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

#pragma once
// The supply: a fixed-displacement pump, a direct-acting relief valve and a gas-charged
// accumulator on the line to the valve's P port. Off: ps is constant (the `ideal` profile).
//
//   C(ps) ṗs = Q_pump − Q_relief(ps) − Q_P,    C = V_line/β(ps) + dV_oil/dps
//   Q_relief = Q_pump (ps − p_crack)/Δp_override for ps > p_crack (0 below), p_crack = p_set − Δp_override
//   accumulator (polytropic gas, p V^n = p0 V0^n): V_oil = V0 (1 − (p0/ps)^(1/n)) above the
//   precharge p0, so dV_oil/dps = V0 (p0/ps)^(1/n) / (n ps); empty (no oil) below it.
//
// With no demand all of the pump's flow goes over the relief and ps settles at p_set
// (FluidParams::supply_pressure_Pa). A demand Q_P < Q_pump lowers ps along the relief's
// override, Q_P/Q_pump · Δp_override; beyond the pump's flow the relief closes and the
// accumulator discharges along its gas law. Its stiff part: (Q_pump/Δp_override + the P
// edges' conductance) / C.

#include "hydroarc/plant/components/cylinder.hpp"
#include "hydroarc/common/param.hpp"

#include <vector>

namespace hydroarc {

struct SupplyParams {
  bool enabled = true;
  double pump_flow_m3_s = 5.0 / 60000.0;
  double relief_override_Pa = 6e5;
  double accumulator_volume_m3 = 0.16e-3;
  double precharge_Pa = 6.0e6;
  double polytropic_index = 1.4;
  double line_volume_m3 = 0.2e-3;

  template <class V> void visit(V& v) {
    v("enabled", enabled, {"-", "pump, relief valve and accumulator (off: constant ps)", "rig profile: on; ideal: off", 0, 1});
    v("pump_flow_m3_s", pump_flow_m3_s, {"m^3/s", "fixed-displacement pump's delivery Q_pump",
      "chosen: 5 L/min, a small power unit (the sine's peak demand is ~3 L/min)", kPositive, 1e-2});
    v("relief_override_Pa", relief_override_Pa, {"Pa", "relief valve's pressure rise from cracking to the full pump flow",
      "chosen: 6 bar; direct-acting relief valves 5-15% of the setting (e.g. Rexroth DBD data)", 1e3, 1e7});
    v("accumulator_volume_m3", accumulator_volume_m3, {"m^3", "accumulator's gas volume at precharge V0 (0: none)",
      "chosen: 0.16 L diaphragm accumulator (HYDAC SBO class 0.075-4 L)", 0, 0.1});
    v("precharge_Pa", precharge_Pa, {"Pa", "accumulator's gas precharge p0 (absolute), below the relief's cracking pressure",
      "chosen: 60 bar, about 0.6 p_set (usual rule 0.6-0.9 of the lowest working pressure)", 1e5, 4e7});
    v("polytropic_index", polytropic_index, {"-", "polytropic index n of the gas (1 isothermal, 1.4 adiabatic nitrogen)",
      "chosen: 1.4, fast (adiabatic) discharges", 1.0, 1.7});
    v("line_volume_m3", line_volume_m3, {"m^3", "oil volume between pump and valve (hose, manifold, filter)",
      "chosen: 0.2 L", 1e-6, 0.1});
  }
};

class Supply {
 public:
  Supply(const SupplyParams& s, const FluidParams& f);

  bool enabled() const { return s_.enabled; }
  /// ps with no demand, Pa: where every run starts.
  double set_pressure() const { return set_; }
  /// dps/dt, Pa/s, at supply pressure ps (Pa) with the valve drawing q_valve (m^3/s).
  double Rate(double ps, double q_valve, const Oil& oil) const {
    return (s_.pump_flow_m3_s - ReliefFlow(ps) - q_valve) / Compliance(ps, oil);
  }
  double ReliefFlow(double ps) const { return ps > crack_ ? relief_conductance_ * (ps - crack_) : 0.0; }
  /// dV/dps of the oil the supply side stores, m^3/Pa: the line's compressibility and the
  /// accumulator's gas.
  double Compliance(double ps, const Oil& oil) const;
  /// Oil stored in the accumulator at ps, m^3 (the gas law).
  double AccumulatorOil(double ps) const;
  /// The rate's self-coupling, 1/s: (relief + `valve_conductance`, m^3/(s Pa)) / C at ps.
  double StiffnessBound(double ps, double valve_conductance, const Oil& oil) const;
  const SupplyParams& params() const { return s_; }

  /// The accumulator's dV_oil/dps = V0 (p0/ps)^(1/n) / (n ps), m^3/Pa, above the precharge:
  /// exactly (std::pow), and as Compliance uses it, from a table (cubic Hermite on the exact
  /// values and slopes, relative error < 1e-13) over the pressures a run meets, exactly
  /// elsewhere (and everywhere when the table would exceed 50 000 nodes). pow and two divisions, five times a period, were a fifth of its cost.
  double AccumulatorCompliance(double ps) const;
  double TabulatedAccumulatorCompliance(double ps) const;

 private:
  SupplyParams s_;
  double set_, crack_, relief_conductance_, inv_n_;
  double line_over_beta0_ = 0;
  double table_lo_ = 0, table_step_ = 1, inv_table_step_ = 1;
  std::vector<double> table_;  ///< at p = table_lo_ + i step: the accumulator's compliance and its slope times the step
};

}  // namespace hydroarc

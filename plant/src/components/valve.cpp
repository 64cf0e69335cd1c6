#include "hydroarc/plant/components/valve.hpp"

#include <numbers>

namespace hydroarc {

Valve::Valve(const ValveParams& v, const SpoolImperfectionParams& s)
    : v_(v),
      edge_gain_(v.rated_flow_m3_s / std::sqrt(v.rated_dp_Pa)),
      inv_command_limit_(1.0 / v.command_limit_V),
      dp_t2_(v.transition_dp_Pa * v.transition_dp_Pa),
      max_edge_gain_(std::max({v.gain_PA, v.gain_AT, v.gain_PB, v.gain_BT})) {
  const double wn = 2 * std::numbers::pi * v.natural_frequency_Hz;
  wn2_ = wn * wn;
  two_zeta_wn_ = 2.0 * v.damping_ratio * wn;
  if (s.enabled) {
    overlap_ = s.overlap;
    inv_open_ = 1.0 / (1.0 - s.overlap);  // rated flow still at full travel
    null_offset_ = s.null_offset;
    half_play_V_ = 0.5 * s.hysteresis * v.command_limit_V;
    // On a full step the spool soon moves at its largest speed, ωv² e_s / (2 ζv ωv) = ωv e_s / (2 ζv);
    // crossing the travel (1) in slew_time_s gives e_s. A small step (error < e_s) is not slowed.
    slew_error_ = 2.0 * v.damping_ratio / (wn * s.slew_time_s);
  }
}

double Valve::OrificeSlopeBound(double dp, double margin_Pa) const {
  // d g / d dp = (dp^2/2 + t^2) / (dp^2 + t^2)^(5/4), largest at dp = 0.
  const double d = std::max(std::abs(dp) - margin_Pa, 0.0);
  const double s2 = d * d + dp_t2_;
  return (0.5 * d * d + dp_t2_) / (s2 * std::sqrt(std::sqrt(s2)));
}

double Valve::OpeningBound(double xv, double u_V) const {
  return max_edge_gain_ * std::min(std::max(std::abs(xv), std::abs(u_V) * inv_command_limit_ + std::abs(null_offset_)), 1.0) +
         v_.null_leak_opening;
}

}  // namespace hydroarc

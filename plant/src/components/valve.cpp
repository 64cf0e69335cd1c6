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

std::array<double, 4> Valve::OrificeSlopeBounds(const std::array<double, 4>& dp, double margin_Pa) const {
#if defined(__SSE2__)
  const __m128d t2 = _mm_set1_pd(dp_t2_), margin = _mm_set1_pd(margin_Pa), half = _mm_set1_pd(0.5);
  const __m128d sign = _mm_set1_pd(-0.0);
  auto pair = [&](const double* p) {
    // std::max(|dp| − margin, 0) is (a < 0 ? 0 : a), which is maxpd(0, a), NaN included;
    // |·| clears the sign bit, as std::abs does.
    const __m128d d = _mm_max_pd(_mm_setzero_pd(), _mm_sub_pd(_mm_andnot_pd(sign, _mm_loadu_pd(p)), margin));
    const __m128d dd = _mm_mul_pd(d, d), s2 = _mm_add_pd(dd, t2);
    const __m128d num = _mm_add_pd(_mm_mul_pd(_mm_mul_pd(half, d), d), t2);
    return _mm_div_pd(num, _mm_mul_pd(s2, _mm_sqrt_pd(_mm_sqrt_pd(s2))));
  };
  std::array<double, 4> r;
  _mm_storeu_pd(&r[0], pair(&dp[0]));
  _mm_storeu_pd(&r[2], pair(&dp[2]));
  return r;
#else
  return {OrificeSlopeBound(dp[0], margin_Pa), OrificeSlopeBound(dp[1], margin_Pa), OrificeSlopeBound(dp[2], margin_Pa),
          OrificeSlopeBound(dp[3], margin_Pa)};
#endif
}

double Valve::OpeningBound(double xv, double u_V) const {
  return max_edge_gain_ * std::min(std::max(std::abs(xv), std::abs(u_V) * inv_command_limit_ + std::abs(null_offset_)), 1.0) +
         v_.null_leak_opening;
}

}  // namespace hydroarc

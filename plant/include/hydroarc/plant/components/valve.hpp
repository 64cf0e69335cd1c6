#pragma once
// The four-way proportional valve (4WRPEH6 class): the spool's drive and position loop,
// and the four metering edges P-A, A-T, P-B, B-T.
//
//   drive:  r = play_w(u)/U_max + x_0            (hysteresis of width w, null offset x_0)
//   spool:  ẍv = ωv² sat(r − xv, e_s) − 2 ζv ωv ẋv   (e_s sets the largest spool speed,
//           ωv e_s / (2 ζv) = 1/T_slew: the slew limit)
//   edge:   Q = k · opening · g(Δp),  k = Q_n / √Δp_n,
//           opening = k_edge · max(±xv − o, 0)/(1 − o) + x_null    (overlap o; the null leak
//           x_null is on every edge and is not scaled by the edge gain)
//           g(Δp) = Δp / (Δp² + Δp_t²)^¼          (√|Δp| sign Δp, finite slope at 0)
//
// The command reaching the valve is piecewise constant (held by the D/A), so the play
// operator is applied once per period by SampledPlant (exact). Its stiff part: none of its
// own; the orifices' conductance k · opening · g'(Δp) enters the chambers' and the supply's.

#include <algorithm>
#include <array>
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "hydroarc/common/param.hpp"

namespace hydroarc {

/// The valve as the data sheet gives it: size, spool bandwidth, edges, D/A.
struct ValveParams {
  double rated_flow_m3_s = 12.0 / 60000.0;
  double rated_dp_Pa = 35e5;
  double natural_frequency_Hz = 80.0;
  double damping_ratio = 0.8;
  double command_limit_V = 10.0;
  double gain_PA = 1.00;
  double gain_AT = 1.03;
  double gain_PB = 0.97;
  double gain_BT = 1.01;
  double null_leak_opening = 0.002;
  double transition_dp_Pa = 0.5e5;
  int dac_bits = 16;

  template <class V> void visit(V& v) {
    v("rated_flow_m3_s", rated_flow_m3_s, {"m^3/s", "flow per edge at full opening and rated_dp",
      "4WRPEH6 nominal flow 12 L/min (range 4...40 L/min); sine peak needs ~25% opening", 1e-6, 1e-2});
    v("rated_dp_Pa", rated_dp_Pa, {"Pa", "pressure drop per edge of the rated flow", "4WRPEH6 data: 35 bar per edge", 1e4, 1e7});
    v("natural_frequency_Hz", natural_frequency_Hz, {"Hz", "spool 2nd-order natural frequency (small signal)",
      "chosen: order of the 4WRPEH6 class (-3 dB near 100 Hz at small signal); with ζ = 0.8 this spool's -3 dB is at 70 Hz", 1, 1000});
    v("damping_ratio", damping_ratio, {"-", "spool damping ratio", "chosen: well damped position loop of the on-board electronics", 0.05, 5});
    v("command_limit_V", command_limit_V, {"V", "command saturation +-U_max", "usual +-10 V of the on-board electronics (EQUATIONS.md)", 0.1, 100});
    v("gain_PA", gain_PA, {"-", "relative gain of edge P-A", "chosen: +-3% edge mismatch of a series valve", 0.5, 1.5});
    v("gain_AT", gain_AT, {"-", "relative gain of edge A-T", "chosen", 0.5, 1.5});
    v("gain_PB", gain_PB, {"-", "relative gain of edge P-B", "chosen", 0.5, 1.5});
    v("gain_BT", gain_BT, {"-", "relative gain of edge B-T", "chosen", 0.5, 1.5});
    v("null_leak_opening", null_leak_opening, {"-", "equivalent opening of each edge at null (leakage), not scaled by the edge gains",
      "chosen: ~0.03 L/min per edge at 50 bar, a zero-lapped spool", 0, 0.05});
    v("transition_dp_Pa", transition_dp_Pa, {"Pa", "width dp_t of the smooth orifice transition at dp = 0",
      "chosen: laminar region of a few tenths of a bar", 1e2, 1e6});
    v("dac_bits", dac_bits, {"bit", "resolution of the command D/A over +-U_max", "paper: 16-bit D/A board", 4, 24});
  }
};

/// What a real spool adds to the data sheet's linear valve. Off: a zero-lapped, offset-free,
/// hysteresis-free spool whose speed is not limited (the `ideal` profile).
struct SpoolImperfectionParams {
  bool enabled = true;
  double overlap = 0.005;
  double hysteresis = 0.001;
  double slew_time_s = 0.008;
  double null_offset = 0.002;

  template <class V> void visit(V& v) {
    v("enabled", enabled, {"-", "overlap, hysteresis, slew limit and null offset of the spool", "rig profile: on; ideal: off", 0, 1});
    v("overlap", overlap, {"-", "spool overlap o, fraction of the travel per side: |xv| < o meters nothing (dead band)",
      "chosen: 0.5%, the middle of a zero-lap spool's tolerance 0-1% (4WRPEH6: zero lap, spool and sleeve in servo quality, RE 29121; plant/README.md \"The spool's overlap\"); until issue 37: 1%, calibrated on the result it judged; proportional valves without spool feedback 5-20%", 0, 0.3});
    v("hysteresis", hysteresis, {"-", "width of the command's hysteresis loop, fraction of U_max",
      "Rexroth 4WRPEH6 data sheet: hysteresis <= 0.2%; chosen 0.1%", 0, 0.05});
    v("slew_time_s", slew_time_s, {"s", "full travel at the spool's largest speed (1/slew_time_s, 1/s); a full step then takes ~1.4x as long 0 -> 100% (its approach is 2nd order)",
      "chosen: 8 ms, so a full step takes ~11 ms 0 -> 100% (4WRPEH6 class: about 10-12 ms)", 1e-4, 1});
    v("null_offset", null_offset, {"-", "spool position at 0 V, fraction of the travel",
      "chosen: 0.2%; a factory-adjusted null drifts by a few 0.1% with temperature", -0.05, 0.05});
  }
};

class Valve {
 public:
  Valve(const ValveParams& v, const SpoolImperfectionParams& s);

  /// Flows through the four edges, m^3/s, positive in the edge's direction (P-A: P to A...).
  struct EdgeFlows {
    double pa = 0, at = 0, pb = 0, bt = 0;
    double Q1() const { return pa - at; }     ///< into the head side
    double Q2() const { return bt - pb; }     ///< out of the rod side
    double supply() const { return pa + pb; } ///< drawn from the P port
  };
  EdgeFlows Flows(double xv, double p1, double p2, double ps, double pt) const {
    xv = std::clamp(xv, -1.0, 1.0);  // the spool's stops
    const double on = std::max(xv - overlap_, 0.0) * inv_open_, off = std::max(-xv - overlap_, 0.0) * inv_open_;
    const double leak = v_.null_leak_opening;
    const std::array<double, 4> g = OrificeRoots({ps - p1, p1 - pt, ps - p2, p2 - pt});
    return {edge_gain_ * (v_.gain_PA * on + leak) * g[0],
            edge_gain_ * (v_.gain_AT * off + leak) * g[1],
            edge_gain_ * (v_.gain_PB * off + leak) * g[2],
            edge_gain_ * (v_.gain_BT * on + leak) * g[3]};
  }

  /// ẍv, 1/s², with the command u (V, after the D/A and the hysteresis) at the drive.
  double SpoolAcceleration(double u_V, double xv, double xv_dot) const {
    const double error = std::clamp(u_V * inv_command_limit_ + null_offset_ - xv, -slew_error_, slew_error_);
    return wn2_ * error - two_zeta_wn_ * xv_dot;
  }

  /// The hysteresis (a play operator of width w on the command, V): the drive follows the
  /// command only once it has moved w/2 past the last turning point. w = 0: u itself.
  double Play(double previous_V, double u_V) const {
    return std::clamp(previous_V, u_V - half_play_V_, u_V + half_play_V_);
  }

  /// The orifice law of one edge without its gain: g(dp) = dp / (dp^2 + dp_t^2)^(1/4).
  double OrificeRoot(double dp) const { return dp / std::sqrt(std::sqrt(dp * dp + dp_t2_)); }
  /// OrificeRoot of four drops, two at a time. The four edges' eight square roots and four
  /// divisions in a chain each were the right-hand side's longest latency; SSE2's packed
  /// square root and division round every lane as the scalar instructions do (IEEE 754:
  /// correctly rounded), so these are OrificeRoot's bits (test Valve.PairedRootsAreOrificeRoot).
  std::array<double, 4> OrificeRoots(const std::array<double, 4>& dp) const {
#if defined(__SSE2__)
    const __m128d t2 = _mm_set1_pd(dp_t2_);
    const __m128d lo = _mm_loadu_pd(&dp[0]), hi = _mm_loadu_pd(&dp[2]);
    const __m128d g_lo = _mm_div_pd(lo, _mm_sqrt_pd(_mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(lo, lo), t2))));
    const __m128d g_hi = _mm_div_pd(hi, _mm_sqrt_pd(_mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(hi, hi), t2))));
    std::array<double, 4> g;
    _mm_storeu_pd(&g[0], g_lo);
    _mm_storeu_pd(&g[2], g_hi);
    return g;
#else
    return {OrificeRoot(dp[0]), OrificeRoot(dp[1]), OrificeRoot(dp[2]), OrificeRoot(dp[3])};
#endif
  }
  /// An upper bound of g'(Δ) for every |Δ| ≥ |dp| − margin (g' falls with |Δ|), 1/√Pa.
  double OrificeSlopeBound(double dp, double margin_Pa) const;
  /// The same for four drops, two at a time (the same bits: see OrificeRoots).
  std::array<double, 4> OrificeSlopeBounds(const std::array<double, 4>& dp, double margin_Pa) const;
  /// The largest metering opening (edge gain included) within a period: the spool at |xv| or
  /// driven to |u|.
  double OpeningBound(double xv, double u_V) const;

  double edge_gain() const { return edge_gain_; }  ///< m^3/(s √Pa) at full opening
  double overlap() const { return overlap_; }
  double command_limit_V() const { return v_.command_limit_V; }
  const ValveParams& params() const { return v_; }

 private:
  ValveParams v_;
  double edge_gain_, inv_command_limit_, dp_t2_;
  double max_edge_gain_;  ///< the largest of the four edges' relative gains
  double wn2_, two_zeta_wn_;
  double overlap_ = 0, inv_open_ = 1, null_offset_ = 0, half_play_V_ = 0;
  double slew_error_ = HUGE_VAL;  ///< largest drive error: the slew limit (inf: none)
};

}  // namespace hydroarc

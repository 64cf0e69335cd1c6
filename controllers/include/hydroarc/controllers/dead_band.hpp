#pragma once
// The valve's dead band undone on the command, as a valve amplifier's dead-band jump does:
// one inverse that applies to whatever a law commands (built in, plug-in, Python), switched for
// every family at once by the config's [model] (fairness: never per law). It knows only
// [model]'s overlap o: the data sheet's, or, with valve_overlap_from = "identification", the one
// fitted to the plant's own excitation record (identification/valve_overlap.hpp); never the
// plant's truth.
//
// The plant meters opening = max(|r| − o, 0)/(1 − o) of its travel for a spool command
// r = u/U_max (plant/components/valve.hpp: the rated flow still at full travel). Its exact
// inverse sends u_c ↦ sign(u_c) (o U_max + (1 − o)|u_c|): the law's u_c, read as "the opening
// times U_max", then reaches the valve as that opening, and ±U_max still map to ±U_max. The
// sign's jump at 0 is smoothed over δ volts (tanh), as smooth dead-zone inverses are (Tao &
// Kokotović 1994 for the inverse; Zhou, Wen & Zhang, IEEE TAC 51(3) 2006, for a smooth one):
// a discontinuous jump would toggle ±o U_max on every sign change of a command that noise
// holds near 0 at rest, a limit cycle of its own. Its price: a gain of (1 − o) + o U_max/δ
// about u_c = 0 (6 at o = 1 %, δ = 0.02 V), which a law's loop sees while the arm rests.
//
//     u = (1 − o) u_c + o U_max tanh(u_c / δ)
//
// Monotone (its slope is positive everywhere), odd, and exact to o U_max (1 − tanh(|u_c|/δ))
// beyond |u_c| of a few δ. A non-finite u_c stays non-finite (the runner refuses it as before).

#include <cmath>
#include <string>

#include "hydroarc/plant/actuator_model.hpp"

namespace hydroarc {

struct DeadBandInverse {
  double overlap = 0;         ///< -, nominal o, a fraction of the spool's travel per side
  double command_limit_V = 10;
  double smoothing_V = 0.02;  ///< δ

  /// The inverse the nominal model's [model] keys describe (valve_overlap, command_limit_V,
  /// dead_band_smoothing_V): the one way the runner and the config check build it.
  static DeadBandInverse Of(const ModelParams& m) {
    return {m.valve_overlap, m.command_limit_V, m.dead_band_smoothing_V};
  }

  double operator()(double u_c) const noexcept {
    return (1.0 - overlap) * u_c + overlap * command_limit_V * std::tanh(u_c / smoothing_V);
  }
};

/// "key: reason" (the [model] key) where the inverse cannot work: an overlap outside [0, 1), a
/// smoothing ≤ 0 or not below U_max; empty otherwise. Run on every config (CheckStudyConfig).
std::string CheckConsistency(const DeadBandInverse& inverse);

}  // namespace hydroarc

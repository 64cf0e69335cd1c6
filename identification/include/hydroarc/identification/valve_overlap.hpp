#pragma once
// The valve's dead band identified from the excitation record: the overlap a dead-band inverse
// needs, measured on the rig rather than read off a data sheet (issue 37: a zero-lap spool's
// lap is a tolerance of 0-1 % of its travel, which a fixed inverse set to the middle cannot hold).
//
// The chambers' flow equations, (3) of the paper with the piston's leakage, hold whatever drove
// the valve:
//   A1 ẋ = Q1 − (V1/βe1) ṗ1 − C_l (p1 − p2),     A2 ẋ = Q2 + (V2/βe2) ṗ2 − C_l (p1 − p2)
// with x the piston travel from the measured angle (the nominal geometry), Q1 into the head side
// and Q2 out of the rod side. The valve meters them through an opening that is the spool's
// position past its lap, per side: with x_s the spool, as the nominal spool model (the data
// sheet's second-order bandwidth) makes it of the recorded command u,
//   x_s > 0:  Q1 = k_v s_PA (x_s − e+ U) √(p_s − p1),   Q2 = k_v s_BT (x_s − e+ U) √(p2 − p_r)
//   x_s < 0:  Q1 = k_v s_AT (x_s + e− U) √(p1 − p_r),   Q2 = k_v s_PB (x_s + e− U) √(p_s − p2)
// (k_v the nominal flow gain, s_* each edge's scale, e± the band's edges as fractions of U).
// Linear in s_*, s_* e±, 1/βe1, 1/βe2 and C_l: eleven columns, every one filtered by the
// identification's f(s) as the paper's least squares are (FitOls), both chambers stacked, solved
// by a column-pivoting QR on scaled columns. The band's half-width is the overlap,
// o = (e+ + e−)/2 (each edge the mean of the two chambers'); (e− − e+)/2 is the spool's null
// offset, which the fit resolves less well (it shares its sign pattern with the edges' gains).
//
// What it assumes, checked on the emulated plant (tests/test_valve_overlap.cpp): the spool
// follows the nominal model (its bandwidth enters through the crossings: the excitation sweeps
// through the band at ~20 V/s, so the spool's lag of a few ms is 0.4 % of U, as large as the band);
// the supply at its nominal pressure (the record has no p_s channel); the null leakage folded
// into the edges. Not modelled, each measured to be small: the sampling's delay (0.2 ms on the rig,
// 0.04 % of U at the crossings' 20 V/s, half the nominal rig's −0.08 % bias), and the band itself
// in the rows (a row with 0 < x_s < e+ U is fitted as a small reverse flow where the truth is
// none); a refit without the rows inside the fitted band would remove the latter.

#include <string>

#include "hydroarc/identification/identification.hpp"
#include "hydroarc/plant/actuator_model.hpp"

namespace hydroarc {

struct ValveOverlapEstimate {
  double overlap = 0;               ///< -, (e+ + e−)/2, fraction of the spool's travel per side
  double edge_plus = 0;             ///< -, e+, where the positive side opens (fraction of U)
  double edge_minus = 0;            ///< -, e−, where the negative side opens, as a positive number when lapped
  double null_offset = 0;           ///< -, (e− − e+)/2: the spool's offset at 0 V (resolved less well)
  double edge_scale[4] = {};        ///< -, s_PA, s_AT, s_BT, s_PB against the nominal flow gain
  double bulk_modulus_Pa[2] = {};   ///< the chambers' effective βe1, βe2 (hoses included)
  double leakage_m3_s_Pa = 0;       ///< C_l
  double residual_rms_m3_s = 0;     ///< of the filtered, stacked equation
  std::size_t samples = 0;          ///< rows per chamber
};

/// Fits the record's flow equations (above). Throws std::runtime_error ("valve fit: ...") where
/// they cannot separate the edges: a record too short, a command that never changes sign, a
/// rank-deficient regressor, an edge scale ≤ 0, an edge beyond 10 % of the travel.
ValveOverlapEstimate FitValveOverlap(const IdentificationRecord& record, const ModelParams& model,
                                     const ExcitationParams& ex);

}  // namespace hydroarc

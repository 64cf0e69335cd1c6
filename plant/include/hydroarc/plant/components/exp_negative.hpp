#pragma once
// e^(−y) and 1 − e^(−y) for y ≥ 0, inline: the right-hand side's exponentials (the chambers'
// bulk-modulus knee, two per evaluation below 38 knees; friction's Gauss weights at low speed)
// were ~9% of a closed-loop period through libm, most of it the call and its dispatch.
//
// The method is libm's own (Tang, ACM TOMS 15, 1989): y = (64 i + j) ln2/64 + r with
// |r| ≤ ln2/128, so e^(−y) = 2^(−i) · 2^(−j/64) · e^(−r): a table of the 64 values 2^(−j/64)
// (each correctly rounded), e^(−r) by its Taylor series to r^5 (the first term left out,
// r^6/720, is 3.5e-17 of the sum), ln2/64 split in two so that k·ln2/64 is exact for k < 2^12.
// Error of e^(−y): ≤ 2 ulp relative (table 0.5, series 1, product 0.5), against libm's < 1.
// 1 − e^(−y) cancels as y → 0: below ln2/128 (where the table's index is 0) it is the series
// of 1 − e^(−y) itself, relative error a few ulp; above, the 2 ulp of e^(−y) ≤ 0.995 become
// at most 2 ulp / (1 − e^(−ln2/128)) ≈ 4e-14 of 1 − e^(−y). So both stay within 1e-13 of the
// exact values (tests/test_plant_physics.cpp, ExpNegative.*), where libm's 1 − exp(−y) erred
// by up to 1.1e-16 / y (2e-10 at the smallest knee ratio the parameters admit).

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

namespace hydroarc {

namespace exp_negative_detail {
inline constexpr std::array<double, 64> kTwoToMinusJ64 = {
    0x1.0000000000000p+0, 0x1.fa7c1819e90d8p-1, 0x1.f50765b6e4540p-1, 0x1.efa1bee615a27p-1,
    0x1.ea4afa2a490dap-1, 0x1.e502ee78b3ff6p-1, 0x1.dfc97337b9b5fp-1, 0x1.da9e603db3285p-1,
    0x1.d5818dcfba487p-1, 0x1.d072d4a07897cp-1, 0x1.cb720dcef9069p-1, 0x1.c67f12e57d14bp-1,
    0x1.c199bdd85529cp-1, 0x1.bcc1e904bc1d2p-1, 0x1.b7f76f2fb5e47p-1, 0x1.b33a2b84f15fbp-1,
    0x1.ae89f995ad3adp-1, 0x1.a9e6b5579fdbfp-1, 0x1.a5503b23e255dp-1, 0x1.a0c667b5de565p-1,
    0x1.9c49182a3f090p-1, 0x1.97d829fde4e50p-1, 0x1.93737b0cdc5e5p-1, 0x1.8f1ae99157736p-1,
    0x1.8ace5422aa0dbp-1, 0x1.868d99b4492edp-1, 0x1.82589994cce13p-1, 0x1.7e2f336cf4e62p-1,
    0x1.7a11473eb0187p-1, 0x1.75feb564267c9p-1, 0x1.71f75e8ec5f74p-1, 0x1.6dfb23c651a2fp-1,
    0x1.6a09e667f3bcdp-1, 0x1.6623882552225p-1, 0x1.6247eb03a5585p-1, 0x1.5e76f15ad2148p-1,
    0x1.5ab07dd485429p-1, 0x1.56f4736b527dap-1, 0x1.5342b569d4f82p-1, 0x1.4f9b2769d2ca7p-1,
    0x1.4bfdad5362a27p-1, 0x1.486a2b5c13cd0p-1, 0x1.44e086061892dp-1, 0x1.4160a21f72e2ap-1,
    0x1.3dea64c123422p-1, 0x1.3a7db34e59ff7p-1, 0x1.371a7373aa9cbp-1, 0x1.33c08b26416ffp-1,
    0x1.306fe0a31b715p-1, 0x1.2d285a6e4030bp-1, 0x1.29e9df51fdee1p-1, 0x1.26b4565e27cddp-1,
    0x1.2387a6e756238p-1, 0x1.2063b88628cd6p-1, 0x1.1d4873168b9aap-1, 0x1.1a35beb6fcb75p-1,
    0x1.172b83c7d517bp-1, 0x1.1429aaea92de0p-1, 0x1.11301d0125b51p-1, 0x1.0e3ec32d3d1a2p-1,
    0x1.0b5586cf9890fp-1, 0x1.0874518759bc8p-1, 0x1.059b0d3158574p-1, 0x1.02c9a3e778061p-1};
inline constexpr double kScale = 0x1.71547652b82fep+6;       // 64 / ln 2
inline constexpr double kStepHi = 0x1.62e42fefa2000p-7;      // ln2/64 to 40 bits
inline constexpr double kStepLo = 0x1.9ef35793c7673p-47;     // the rest of ln2/64
inline constexpr double kShift = 0x1.8p52;                   // x + kShift: x rounded to an integer, in the low bits
inline constexpr double kHalfStep = 0x1.62e42fefa39efp-8;    // ln2/128
inline constexpr double kLargest = 44.0;  // 64 y / ln2 < 2^12: k·kStepHi exact
}  // namespace exp_negative_detail

/// e^(−y) for 0 ≤ y ≤ 44 (what the plant asks: ≤ 38 knees, Gauss weights to 6²), within 2 ulp;
/// libm's exp(−y) elsewhere (and for NaN).
inline double ExpNegative(double y) {
  using namespace exp_negative_detail;
  if (!(y >= 0.0 && y <= kLargest)) return std::exp(-y);
  const double shifted = y * kScale + kShift;
  const auto k = static_cast<std::uint32_t>(std::bit_cast<std::uint64_t>(shifted));  // round(64 y / ln2) < 2^12
  const double kd = shifted - kShift;
  // −r = k ln2/64 − y: the first difference is exact (k·kStepHi has ≤ 52 bits; Sterbenz).
  const double s = (kd * kStepHi - y) + kd * kStepLo;
  const double series = 1.0 + s * (1.0 + s * (0.5 + s * (1.0 / 6.0 + s * (1.0 / 24.0 + s * (1.0 / 120.0)))));
  const double two_to_minus_i = std::bit_cast<double>(static_cast<std::uint64_t>(1023 - (k >> 6)) << 52);
  return kTwoToMinusJ64[k & 63] * two_to_minus_i * series;
}

/// 1 − e^(−y) for y ≥ 0, within 1e-13 relative (see above); 1 − ExpNegative(y) for y < 0.
inline double OneMinusExpNegative(double y) {
  if (y >= 0.0 && y < exp_negative_detail::kHalfStep)  // the series without its 1: no cancellation
    return y * (1.0 - y * (0.5 - y * (1.0 / 6.0 - y * (1.0 / 24.0 - y * (1.0 / 120.0 - y * (1.0 / 720.0))))));
  return 1.0 - ExpNegative(y);
}

}  // namespace hydroarc

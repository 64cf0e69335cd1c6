#pragma once
// Standard normal variates by the ziggurat method (Marsaglia & Tsang, J. Stat. Softw. 5(8),
// 2000, in Doornik's formulation, "An Improved Ziggurat Method to Generate Normal Random
// Samples", 2005): 128 layers, R = 3.442619855899, one 64-bit draw per variate on the fast
// path (99% of the draws), the exact tail by Marsaglia's method. The sensors draw four
// normals per sample; std::normal_distribution's polar method (two uniforms, a log and a
// square root per pair, 21% rejected) was a tenth of a closed-loop period.

#include <array>
#include <cmath>
#include <cstdint>

namespace hydroarc {

class ZigguratNormal {
 public:
  ZigguratNormal();

  /// One N(0, 1) variate from `engine` (a 64-bit generator, e.g. std::mt19937_64).
  template <class Engine> double operator()(Engine& engine) const {
    for (;;) {
      const std::uint64_t r = engine();
      const auto i = static_cast<unsigned>(r & 0x7F);                         // the layer: 7 low bits
      const double u = 2.0 * static_cast<double>(r >> 11) * 0x1.0p-53 - 1.0;  // in [-1, 1): 53 high bits
      if (std::abs(u) < ratio_[i]) return u * x_[i];                          // inside the layer's box
      if (i == 0) return Tail(engine, u < 0);
      const double x = u * x_[i];
      const double f0 = std::exp(-0.5 * (x_[i] * x_[i] - x * x));
      const double f1 = std::exp(-0.5 * (x_[i + 1] * x_[i + 1] - x * x));
      if (f1 + Uniform(engine) * (f0 - f1) < 1.0) return x;  // under the density in the wedge
    }
  }

  static constexpr int kLayers = 128;
  static constexpr double kR = 3.442619855899;            ///< start of the tail
  static constexpr double kV = 9.91256303526217e-3;       ///< area of each layer

 private:
  template <class Engine> static double Uniform(Engine& engine) {
    return (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53;  // in (0, 1)
  }
  template <class Engine> static double Tail(Engine& engine, bool negative) {
    double x, y;
    do {
      x = std::log(Uniform(engine)) / kR;
      y = std::log(Uniform(engine));
    } while (-2.0 * y < x * x);
    return negative ? x - kR : kR - x;
  }

  std::array<double, kLayers + 1> x_{};
  std::array<double, kLayers> ratio_{};
};

}  // namespace hydroarc

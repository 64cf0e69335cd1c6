#include "hydroarc/plant/ziggurat.hpp"

namespace hydroarc {

// The layers' right edges x_i (equal areas kV) and the ratios x_{i+1}/x_i of the fast path.
ZigguratNormal::ZigguratNormal() {
  double f = std::exp(-0.5 * kR * kR);
  x_[0] = kV / f;  // the bottom layer, with the tail: V / f(R)
  x_[1] = kR;
  x_[kLayers] = 0;
  for (int i = 2; i < kLayers; ++i) {
    x_[i] = std::sqrt(-2.0 * std::log(kV / x_[i - 1] + f));
    f = std::exp(-0.5 * x_[i] * x_[i]);
  }
  for (int i = 0; i < kLayers; ++i) ratio_[i] = x_[i + 1] / x_[i];
}

}  // namespace hydroarc

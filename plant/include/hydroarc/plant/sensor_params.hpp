#pragma once
// The sensors' data sheet: resolution, noise, the noise's seed and generator. Apart from the
// sensors' simulation (sensors.hpp), so that a header that only declares parameters
// (params.hpp, and through it the controllers' nominal model) pulls in no generator.

#include <numbers>
#include <string>

#include "hydroarc/common/param.hpp"

namespace hydroarc {

/// What the controller can measure. Angle: 16-bit encoder counts plus white noise below
/// one count; pressures: 16-bit over [0, range] plus white noise.
struct SensorParams {
  double angle_resolution_rad = 2 * std::numbers::pi / 65536.0;
  double angle_noise_rad = 2e-5;
  double pressure_range_Pa = 25e6;
  int pressure_bits = 16;
  double pressure_noise_Pa = 5e3;
  int seed = 1;
  std::string normal_generator = "ziggurat";

  template <class V> void visit(V& v) {
    v("angle_resolution_rad", angle_resolution_rad, {"rad", "angle quantisation step", "paper: 16-bit, 2 pi / 2^16 = 9.59e-5", 0, 0.1});
    v("angle_noise_rad", angle_noise_rad, {"rad", "angle noise (std. dev.) before quantisation", "chosen: 0.2 count", 0, 0.1});
    v("pressure_range_Pa", pressure_range_Pa, {"Pa", "pressure transducer full scale",
      "chosen: 250 bar (GEFRAN KS range); the paper's '1.5 Pa' would be a 1 bar range, implausible", 1e5, 1e9});
    v("pressure_bits", pressure_bits, {"bit", "pressure A/D resolution", "paper: 16-bit A/D", 4, 24});
    v("pressure_noise_Pa", pressure_noise_Pa, {"Pa", "pressure noise (std. dev.)", "chosen: 0.02% of full scale", 0, 1e6});
    v("seed", seed, {"-", "seed of the sensor-noise generator (a run's noise is fixed by it)", "default", 0, 2147483647});
    v("normal_generator", normal_generator, {"-", "how the noise's N(0, 1) variates are drawn from the seeded mt19937_64: "
      "\"ziggurat\" (Marsaglia-Tsang, fast) or \"polar\" (std::normal_distribution, the noise of studies before it)",
      "chosen: ziggurat", 0, 0});
  }
};

}  // namespace hydroarc

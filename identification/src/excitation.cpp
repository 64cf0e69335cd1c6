#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "hydroarc/identification/identification.hpp"
#include "hydroarc/plant/sampled_plant.hpp"
#include "hydroarc/plant/sensors.hpp"

namespace hydroarc {

IdentificationRecord RunExcitation(const PlantParams& plant_params, const ExcitationParams& ex, Posture posture) {
  const SampledPlant plant(plant_params, posture);
  Sensors sensors(plant_params.sensors, 100);
  const double T = plant.period();
  const std::size_t n = static_cast<std::size_t>(std::lround(ex.duration_s / T)) + 1;
  const std::size_t m = ex.frequencies_Hz.size();
  IdentificationRecord r;
  r.period_s = T;
  for (auto* v : {&r.t, &r.u, &r.q, &r.p1, &r.p2}) v->reserve(n);

  // The slow triangle: from 0 out to +a at speed_out, back to -a at speed_back, and so on.
  const double a = ex.triangle_amplitude_rad;
  const double t_out = 2 * a / ex.speed_out_rad_s, t_back = 2 * a / ex.speed_back_rad_s;
  auto triangle = [&](double t) {
    if (a <= 0) return 0.0;  // plain centring loop
    if (t < a / ex.speed_out_rad_s) return ex.speed_out_rad_s * t;  // first half leg from 0
    double tau = std::fmod(t - a / ex.speed_out_rad_s, t_out + t_back);
    return tau < t_back ? a - ex.speed_back_rad_s * tau : -a + ex.speed_out_rad_s * (tau - t_back);
  };
  SampledState s;
  s.x = plant.joint().RestState(0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * T;
    const Measurement y = sensors.Sample(s.x);
    double u = ex.loop_gain_V_rad * (triangle(t) - y.q_rad);
    for (std::size_t i = 0; i < m; ++i) {
      // Schroeder phases keep the crest factor of the sum low.
      const double phase = -std::numbers::pi * static_cast<double>(i * (i + 1)) / static_cast<double>(m);
      u += ex.amplitudes_V[i] * std::sin(2 * std::numbers::pi * ex.frequencies_Hz[i] * t + phase);
    }
    r.t.push_back(t);
    r.u.push_back(plant.DacOutput(u));
    r.q.push_back(y.q_rad);
    r.p1.push_back(y.p1_Pa);
    r.p2.push_back(y.p2_Pa);
    plant.Step(s, u);
    if (!s.x.allFinite())
      throw std::runtime_error(fmt::format("excitation run diverged (non-finite state) at t = {:.3f} s", t));
    const double travel = plant.joint().geometry().Travel(s.x[kQ]);
    if (travel < 0 || travel > plant.joint().geometry().stroke)
      throw std::runtime_error(fmt::format("excitation left the stroke at t = {:.3f} s; lower the amplitudes", t));
  }
  return r;
}

}  // namespace hydroarc

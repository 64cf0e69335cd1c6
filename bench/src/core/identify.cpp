#include "hydroarc/bench/core/identify.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace hydroarc {

IdentificationSummary Identify(const StudyConfig& c, const std::optional<IdentificationRecord>& record,
                               const std::string& seed_from, Fits fits) {
  if (seed_from != "ols" && seed_from != "paper" && seed_from != "ceres")
    throw std::invalid_argument(fmt::format("--method: '{}' is not ols, paper or ceres", seed_from));
  if (fits == Fits::kSeedOnly && seed_from != "ols")
    throw std::invalid_argument("Identify: only the default OLS can be fitted alone");
  const IdentificationRecord r = record ? *record : RunExcitation(c.plant, c.identification, Posture::B);
  const FilteredRegression reg = BuildRegression(r, c.model, c.identification);
  IdentificationSummary s;
  s.samples = r.q.size();
  // The paper's three columns are fitted for comparison; where a load makes them unphysical
  // (f < 0 under -30 N m, say) that is a result, not a reason to refuse the default fit.
  if (fits == Fits::kAll) {
    try {
      s.paper = FitOls(reg, Regressor::kPaper);
    } catch (const std::runtime_error& e) {
      if (seed_from == "paper") throw;
      s.paper.method = "filtered OLS, the paper's 3 columns";
      s.paper_refused = e.what();
    }
  }
  s.ols = FitOls(reg, Regressor::kRig);
  if (fits == Fits::kAll) s.ceres = FitCeres(reg, s.ols);
  const PostureLoad load = ComputePostureLoad(c.plant.links, c.plant.posture_b);
  s.truth.method = "emulated plant (Posture B)";
  s.truth.J = load.inertia_kgm2;
  s.truth.D = c.plant.friction.viscous_Nms_rad;
  s.truth.f = load.coulomb_Nm;
  // In the regression's terms x'F = ... + k q − D1n: the hoses' k_h (q − q_h) and a constant
  // external torque b (d = +b helps the motion, so x'F lacks it: D1n = b + k_h q_h).
  const double k_h = c.plant.hoses.enabled ? c.plant.hoses.stiffness_Nm_rad : 0.0;
  const DisturbanceParams& d = c.plant.disturbance;
  const bool constant = d.step_Nm == 0 && d.sine_amplitude_Nm == 0;
  s.truth_offset = constant ? fmt::format("{:.3f}", d.bias_Nm + k_h * c.plant.hoses.neutral_angle_rad) : "-";
  s.truth_spring = fmt::format("{:.3f}", k_h);
  s.truth_presliding = c.plant.friction.model != "static"
      ? fmt::format("{:.2e}", load.coulomb_Nm / c.plant.friction.bristle_stiffness_Nm_rad) : "-";
  // The valve's overlap from the same record: a result of its own, never a reason to refuse θ̂(0).
  try {
    s.valve = FitValveOverlap(r, c.model, c.identification);
  } catch (const std::runtime_error& e) {
    s.valve_refused = e.what();
  }
  s.truth_overlap = ModelOf(c.plant).valve_overlap;  // the plant's data sheet as if exact: 0 with its imperfections off
  s.overlap_seeds_model = c.model.valve_overlap_from == "identification";
  s.seeded_from = seed_from;
  const Estimate& from = seed_from == "ols" ? s.ols : seed_from == "paper" ? s.paper : s.ceres;
  s.theta0 = SeedTheta(from, c.model.bulk_modulus_Pa);
  return s;
}

Seed SeedFromIdentification(const StudyConfig& c, const std::optional<IdentificationRecord>& record,
                            const std::string& seed_from, Fits fits) {
  Seed s;
  s.theta0 = c.controllers.Get<ArcParams>("arc").theta0;
  try {
    s.record = record ? *record : RunExcitation(c.plant, c.identification, Posture::B);
    s.identified = Identify(c, s.record, seed_from, fits);
    s.theta0 = s.identified->theta0;
  } catch (const std::runtime_error& e) {  // a degenerate record; a bad --method is an invalid_argument
    s.identified.reset();
    s.refused = e.what();
  }
  return s;
}

double InverseOverlap(const ValveOverlapEstimate& valve) {
  return std::clamp(valve.overlap, 0.0, kMaxIdentifiedOverlap);
}

void ApplySeed(StudyConfig& c, const Seed& seed) {
  SeedControllers(c.controllers, {seed.theta0});
  if (c.model.valve_overlap_from == "identification" && seed.identified && seed.identified->valve)
    c.model.valve_overlap = InverseOverlap(*seed.identified->valve);
}

std::string IdentificationTable(const IdentificationSummary& s) {
  auto pct = [&](double v, double truth) { return 100.0 * (v - truth) / truth; };
  std::string out = fmt::format("{:<38} {:>22} {:>24} {:>20} {:>11} {:>9}\n", "method", "J (kg m^2)",
                                "D_f (N m s/rad)", "f (N m)", "resid (N m)", "time (s)");
  out += fmt::format("{:<38} {:>22.5f} {:>24.4f} {:>20.4f}\n", s.truth.method, s.truth.J, s.truth.D, s.truth.f);
  if (!s.paper_refused.empty()) out += fmt::format("{} refused: {}\n", s.paper.method, s.paper_refused);
  for (const Estimate* e : {&s.paper, &s.ols, &s.ceres})
    if (e != &s.paper || s.paper_refused.empty())
    out += fmt::format("{:<38} {:>8.5f}±{:.5f} ({:+.2f}%) {:>8.3f}±{:.3f} ({:+.2f}%) {:>7.3f}±{:.3f} ({:+.2f}%) {:>11.4g} {:>9.3f}\n",
                       e->method, e->J, e->se_J, pct(e->J, s.truth.J), e->D, e->se_D, pct(e->D, s.truth.D), e->f,
                       e->se_f, pct(e->f, s.truth.f), e->residual_rms_Nm, e->seconds);
  out += fmt::format("condition number of the scaled regressor: {:.3g} (paper's 3 columns: {:.3g}); Ceres: {}\n",
                     s.ols.condition_number, s.paper.condition_number, s.ceres.termination);
  for (const Estimate* e : {&s.ols, &s.ceres})
    out += fmt::format("{}: D1n(q = 0) = {:.4f} ± {:.4f} N m, k = {:.4f} ± {:.4f} N m/rad, pre-sliding x_c = {:.3g} rad\n",
                       e->method, e->offset_Nm, e->se_offset, e->spring_Nm_rad, e->se_spring, e->presliding_rad);
  out += fmt::format("θ̂(0) from {}: [{:.6g}]\n", s.seeded_from, fmt::join(s.theta0, ", "));
  if (s.valve)
    out += fmt::format("valve (flow equations): overlap {:.3f}% of the travel (truth {:.3f}%), edges e+ = {:.3f}%, e- = {:.3f}%, "
                       "null offset {:+.3f}%, βe {:.3g} / {:.3g} Pa{}\n",
                       100 * s.valve->overlap, 100 * s.truth_overlap, 100 * s.valve->edge_plus, 100 * s.valve->edge_minus,
                       100 * s.valve->null_offset, s.valve->bulk_modulus_Pa[0], s.valve->bulk_modulus_Pa[1],
                       s.overlap_seeds_model ? "; seeds [model] valve_overlap" : "");
  else
    out += fmt::format("valve (flow equations) refused: {}\n", s.valve_refused);
  return out;
}

std::string IdentifiedToml(const IdentificationSummary& s) {
  std::string out = "# hydroarc identify: θ̂(0) = [1/J, D_f/J, f/J, D1n/J, βe, 0, 0] from the " + s.seeded_from + " fit\n";
  out += fmt::format("# {} samples; truth J = {:.6g}, D_f = {:.6g}, f = {:.6g}\n", s.samples, s.truth.J, s.truth.D, s.truth.f);
  for (const Estimate* e : {&s.paper, &s.ols, &s.ceres})
    if (e != &s.paper || s.paper_refused.empty())
    out += fmt::format("# {}: J = {:.6g} ± {:.2g}, D_f = {:.6g} ± {:.2g}, f = {:.6g} ± {:.2g}, D1n = {:.4g}, k = {:.4g}\n",
                       e->method, e->J, e->se_J, e->D, e->se_D, e->f, e->se_f, e->offset_Nm, e->spring_Nm_rad);
  out += fmt::format("\n[controllers.arc]\ntheta0 = [{:.17g}]\n", fmt::join(s.theta0, ", "));
  if (s.overlap_seeds_model && s.valve)  // as ApplySeed would
    out += fmt::format("\n# the valve's overlap from its flow equations ([model] valve_overlap_from = \"identification\")\n"
                       "[model]\nvalve_overlap = {:.17g}\n", InverseOverlap(*s.valve));
  return out;
}

}  // namespace hydroarc

#include "hydroarc/bench/identify.hpp"

#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace hydroarc {

IdentificationSummary Identify(const StudyConfig& c, const std::optional<IdentificationRecord>& record,
                               const std::string& seed_from) {
  if (seed_from != "ols" && seed_from != "ceres")
    throw std::invalid_argument(fmt::format("--method: '{}' is not ols or ceres", seed_from));
  const IdentificationRecord r = record ? *record : RunExcitation(c.plant, c.identification, Posture::B);
  const FilteredRegression reg = BuildRegression(r, c.model, c.identification);
  IdentificationSummary s;
  s.samples = r.q.size();
  s.ols = FitOls(reg);
  s.ceres = FitCeres(reg, s.ols);
  const PostureLoad load = ComputePostureLoad(c.plant.links, c.plant.posture_b);
  s.truth.method = "emulated plant (Posture B)";
  s.truth.J = load.inertia_kgm2;
  s.truth.D = c.plant.friction.viscous_Nms_rad;
  s.truth.f = load.coulomb_Nm;
  s.seeded_from = seed_from;
  s.theta0 = SeedTheta(seed_from == "ols" ? s.ols : s.ceres, c.model.bulk_modulus_Pa);
  return s;
}

Seed SeedFromIdentification(const StudyConfig& c, const std::optional<IdentificationRecord>& record,
                            const std::string& seed_from) {
  Seed s;
  s.theta0 = c.controllers.arc.theta0;
  try {
    s.record = record ? *record : RunExcitation(c.plant, c.identification, Posture::B);
    s.identified = Identify(c, s.record, seed_from);
    s.theta0 = s.identified->theta0;
  } catch (const std::runtime_error& e) {  // a degenerate record; a bad --method is an invalid_argument
    s.identified.reset();
    s.refused = e.what();
  }
  return s;
}

std::string IdentificationTable(const IdentificationSummary& s) {
  auto pct = [&](double v, double truth) { return 100.0 * (v - truth) / truth; };
  std::string out = fmt::format("{:<28} {:>22} {:>24} {:>20} {:>11} {:>9}\n", "method", "J (kg m^2)",
                                "D_f (N m s/rad)", "f (N m)", "resid (N m)", "time (s)");
  out += fmt::format("{:<28} {:>22.5f} {:>24.4f} {:>20.4f}\n", s.truth.method, s.truth.J, s.truth.D, s.truth.f);
  for (const Estimate* e : {&s.ols, &s.ceres})
    out += fmt::format("{:<28} {:>8.5f}±{:.5f} ({:+.2f}%) {:>8.3f}±{:.3f} ({:+.2f}%) {:>7.3f}±{:.3f} ({:+.2f}%) {:>11.4g} {:>9.3f}\n",
                       e->method, e->J, e->se_J, pct(e->J, s.truth.J), e->D, e->se_D, pct(e->D, s.truth.D), e->f,
                       e->se_f, pct(e->f, s.truth.f), e->residual_rms_Nm, e->seconds);
  out += fmt::format("condition number of the scaled regressor: {:.3g}; Ceres: {}; D1n = {:.4f} ± {:.4f} N m\n",
                     s.ols.condition_number, s.ceres.termination, s.ceres.offset_Nm, s.ceres.se_offset);
  out += fmt::format("θ̂(0) from {}: [{:.6g}]\n", s.seeded_from, fmt::join(s.theta0, ", "));
  return out;
}

std::string IdentifiedToml(const IdentificationSummary& s) {
  std::string out = "# hydroarc identify: θ̂(0) = [1/J, D_f/J, f/J, 0, βe, 0, 0] from the " + s.seeded_from + " fit\n";
  out += fmt::format("# {} samples; truth J = {:.6g}, D_f = {:.6g}, f = {:.6g}\n", s.samples, s.truth.J, s.truth.D, s.truth.f);
  for (const Estimate* e : {&s.ols, &s.ceres})
    out += fmt::format("# {}: J = {:.6g} ± {:.2g}, D_f = {:.6g} ± {:.2g}, f = {:.6g} ± {:.2g}\n", e->method, e->J,
                       e->se_J, e->D, e->se_D, e->f, e->se_f);
  out += fmt::format("\n[controllers.arc]\ntheta0 = [{:.17g}]\n", fmt::join(s.theta0, ", "));
  return out;
}

}  // namespace hydroarc

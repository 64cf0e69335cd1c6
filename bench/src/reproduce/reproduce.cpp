#include "hydroarc/bench/reproduce/reproduce.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <span>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/files.hpp"
#include "hydroarc/bench/core/identify.hpp"
#include "hydroarc/bench/core/outputs.hpp"
#include "hydroarc/bench/core/plugins.hpp"
#include "hydroarc/bench/core/runner.hpp"
#include "hydroarc/bench/core/study_config.hpp"
#include "hydroarc/bench/population/population_tuning.hpp"
#include "hydroarc/bench/population/sweep.hpp"
#include "hydroarc/common/digest.hpp"
#include "hydroarc/plant/effects.hpp"
#include "hydroarc/plant/posture.hpp"
#include "hydroarc/reports/report.hpp"

#ifndef HYDROARC_COMMIT
#define HYDROARC_COMMIT "unknown"
#endif

namespace hydroarc {

const char* PaperGainsToml() { return ShippedConfigText("paper_gains.toml"); }

namespace {

using reports::Table;


std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
  return buf;
}

std::string OnOff(bool on) { return on ? "on" : "off"; }

// The shipped population-tuned gains (`make tune`), embedded at build time.
toml::table PopulationTunedToml() {
  return ParseToml(ShippedConfigText("population_tuned.toml"), "bench/configs/population_tuned.toml");
}

// `c` with every family's population-tuned gains (the default study's, the seed table's and
// the held-out sweep's); its plant and θ̂(0) as they were. The programs' defaults hold them
// already; a user's config may have set others, which the default study does not run.
StudyConfig WithPopulationTunedGains(StudyConfig c) { return WithShippedConfig(std::move(c), "population_tuned.toml"); }

}  // namespace

std::string ProfileNote(const PlantParams& p) {
  std::vector<std::string> effects;
  for (const PlantEffect& e : PlantEffects()) effects.push_back(fmt::format("{} {}", e.name, OnOff(e.is_on(p))));
  return fmt::format(
      "**Plant profile: `{}`.** The rig's effects (plant/README.md): {}. The controllers know only their nominal "
      "`[model]` and the sensors, never the plant they run on.",
      p.profile, fmt::join(effects, ", "));
}

reports::Table PlantTable(const PlantParams& p) {
  const ActuatorModel m = ActuatorModel::FromParams(p);
  const PostureLoad a = LoadOf(p, Posture::A), b = LoadOf(p, Posture::B);
  auto omega_h = [&](const PostureLoad& l) {  // hydraulic natural frequency at q = 0
    const double k = p.fluid.bulk_modulus_Pa * m.StiffnessFactor(0.0) * m.Lever(0.0) * m.Lever(0.0);
    return std::sqrt(k / l.inertia_kgm2) / (2 * M_PI);
  };
  Table t;
  t.header = {"quantity", "value", "unit"};
  t.rows = {
      {"moment of inertia J, Posture A / B", fmt::format("{:.3f} / {:.3f}", a.inertia_kgm2, b.inertia_kgm2), "kg m^2"},
      {"Coulomb friction F_c, Posture A / B", fmt::format("{:.2f} / {:.2f}", a.coulomb_Nm, b.coulomb_Nm), "N m"},
      {"tilting moment on the swing bearing, A / B", fmt::format("{:.1f} / {:.1f}", a.tilting_moment_Nm, b.tilting_moment_Nm), "N m"},
      {"viscous friction D_f", fmt::format("{:.1f}", p.friction.viscous_Nms_rad), "N m s/rad"},
      {"friction model", p.friction.model + fmt::format(" (F_s/F_c = {:.2f}, pre-sliding {:.1e} rad)",
                                                        p.friction.stiction_ratio, b.coulomb_Nm / p.friction.bristle_stiffness_Nm_rad), ""},
      {"cylinder bore / rod / stroke", fmt::format("{:.0f} / {:.0f} / {:.0f}", 1e3 * p.cylinder.bore_m, 1e3 * p.cylinder.rod_m,
                                                   1e3 * p.cylinder.stroke_m), "mm"},
      {"lever x'(q) at q = -0.7 / 0 / +0.7 rad", fmt::format("{:.4f} / {:.4f} / {:.4f}", m.Lever(-0.7), m.Lever(0.0), m.Lever(0.7)), "m/rad"},
      {"ideal feedforward (A1^2/V1 + A2^2/V2) x' at q = -0.7 / 0 / +0.7", fmt::format("{:.5f} / {:.5f} / {:.5f}",
          m.StiffnessFactor(-0.7) * m.Lever(-0.7), m.StiffnessFactor(0.0) * m.Lever(0.0), m.StiffnessFactor(0.7) * m.Lever(0.7)), "m^2/rad"},
      {"supply / return pressure (absolute)", fmt::format("{:.1f} / {:.1f}", p.fluid.supply_pressure_Pa / 1e5, p.fluid.tank_pressure_Pa / 1e5), "bar"},
      {"effective bulk modulus β0", fmt::format("{:.2f}", p.fluid.bulk_modulus_Pa / 1e9), "GPa"},
      {"hydraulic natural frequency at q = 0, A / B", fmt::format("{:.0f} / {:.0f}", omega_h(a), omega_h(b)), "Hz"},
      {"valve rated flow per edge at 35 bar", fmt::format("{:.1f}", p.valve.rated_flow_m3_s * 60000), "L/min"},
      {"spool natural frequency / damping", fmt::format("{:.0f} / {:.2f}", p.valve.natural_frequency_Hz, p.valve.damping_ratio), "Hz / -"},
      {"edge gains P-A, A-T, P-B, B-T", fmt::format("{:.2f}, {:.2f}, {:.2f}, {:.2f}", p.valve.gain_PA, p.valve.gain_AT,
                                                     p.valve.gain_PB, p.valve.gain_BT), "-"},
      {"angle resolution / noise", fmt::format("{:.3e} / {:.1e}", p.sensors.angle_resolution_rad, p.sensors.angle_noise_rad), "rad"},
      {"pressure quantisation / noise", fmt::format("{:.0f} / {:.0f}", p.sensors.pressure_range_Pa / std::ldexp(1.0, p.sensors.pressure_bits),
                                                    p.sensors.pressure_noise_Pa), "Pa"},
  };
  // The rig's effects, each with its parameters or what stands in for it when off.
  for (const PlantEffect& e : PlantEffects()) t.rows.push_back({std::string(e.quantity), e.summary(p), std::string(e.unit)});
  t.rows.push_back({"control period / RK4 sub-steps / delay", fmt::format("{:.1f} ms / {} / {:.2f} ms",
                    1e3 * p.sampling.period_s, p.sampling.substeps, 1e3 * p.sampling.delay_s), ""});
  return t;
}

namespace {

// The rows of a table the paper does not have (a plug-in's): every value as the config holds it.
class GainRows {
 public:
  GainRows(Table& t, std::string who, std::string prefix = {}) : t_(t), who_(std::move(who)), prefix_(std::move(prefix)) {}
  template <class T> void section(std::string_view key, T& sub) {
    GainRows inner(t_, who_, prefix_ + std::string(key) + ".");
    sub.visit(inner);
  }
  void operator()(std::string_view key, double& v, const ParamMeta& m) { Row(key, fmt::format("{:.4g}", v), m); }
  void operator()(std::string_view key, int& v, const ParamMeta& m) { Row(key, fmt::format("{}", v), m); }
  void operator()(std::string_view key, bool& v, const ParamMeta& m) { Row(key, v ? "true" : "false", m); }
  void operator()(std::string_view key, std::string& v, const ParamMeta& m) { Row(key, v, m); }
  void operator()(std::string_view key, std::span<double> v, const ParamMeta& m) {
    Row(key, fmt::format("[{:.4g}]", fmt::join(v, ", ")), m);
  }

 private:
  void Row(std::string_view key, const std::string& value, const ParamMeta& m) {
    t_.rows.push_back({who_, prefix_ + std::string(key), "-", value, std::string(m.unit)});
  }
  Table& t_;
  std::string who_, prefix_;
};

Table IdentificationTableOf(const IdentificationSummary& s) {
  Table t;
  t.header = {"", "J (kg m^2)", "D_f (N m s/rad)", "f (N m)", "residual rms (N m)", "time (s)", "D1n at q = 0 (N m)",
              "k (N m/rad)", "pre-sliding x_c (rad)"};
  t.rows.push_back({"truth (emulated plant, Posture B)", fmt::format("{:.4f}", s.truth.J), fmt::format("{:.3f}", s.truth.D),
                    fmt::format("{:.3f}", s.truth.f), "", "", s.truth_offset, s.truth_spring, s.truth_presliding});
  for (const Estimate* e : {&s.paper, &s.ols, &s.ceres}) {
    const bool three = e == &s.paper;
    if (three && !s.paper_refused.empty()) {
      t.rows.push_back({e->method + " (refused: " + s.paper_refused + ")", "-", "-", "-", "-", "-", "-", "-", "-"});
      continue;
    }
    t.rows.push_back({e->method, fmt::format("{:.4f} ± {:.4f} ({:+.1f}%)", e->J, e->se_J, 100 * (e->J / s.truth.J - 1)),
                      fmt::format("{:.3f} ± {:.3f} ({:+.1f}%)", e->D, e->se_D, 100 * (e->D / s.truth.D - 1)),
                      fmt::format("{:.3f} ± {:.3f} ({:+.1f}%)", e->f, e->se_f, 100 * (e->f / s.truth.f - 1)),
                      fmt::format("{:.3f}", e->residual_rms_Nm), fmt::format("{:.3f}", e->seconds),
                      three ? "-" : fmt::format("{:.3f} ± {:.3f}", e->offset_Nm, e->se_offset),
                      three ? "-" : fmt::format("{:.3f} ± {:.3f}", e->spring_Nm_rad, e->se_spring),
                      three || e->presliding_rad == 0 ? "- (static s(q̇))" : fmt::format("{:.2e}", e->presliding_rad)});
  }
  return t;
}

// ARC on Sets 1-4 from each seed, on the config's plant (identified once already: `seed`) and
// on the same with a 20 N m load. One identification per plant gives all three fits.
Table SeedTable(const StudyConfig& cfg, const Seed& seed, unsigned threads) {
  Table t;
  t.header = {"plant", "θ̂(0) from", "θ̂(0) = [1/J, D_f/J, f/J, D1n/J]", "ARC μ (rad)", "ARC M (rad)"};
  for (double load : {0.0, 20.0}) {
    StudyConfig plant = cfg;
    plant.plant.disturbance.bias_Nm += load;
    const Seed s = load == 0.0 ? seed : SeedFromIdentification(plant);
    ApplySeed(plant, s);  // the identified overlap, where the gains' regime asks for it (θ̂(0) is set per row below)
    const std::string name = load == 0 ? "default" : fmt::format("with a {:+.0f} N m load", load);
    std::vector<std::pair<std::string, std::optional<std::array<double, 7>>>> seeds = {
        {"the paper's θ̂(0) (the config's)", cfg.controllers.Get<ArcParams>("arc").theta0}};
    const double beta = cfg.model.bulk_modulus_Pa;
    if (!s.identified) {
      seeds.push_back({"identification refused: " + s.refused, std::nullopt});
    } else {
      const IdentificationSummary& id = *s.identified;
      seeds.push_back({id.paper_refused.empty() ? "the paper's 3-column OLS"
                                                : "the paper's 3-column OLS (refused: " + id.paper_refused + ")",
                       id.paper_refused.empty() ? std::optional(SeedTheta(id.paper, beta)) : std::nullopt});
      seeds.push_back({"OLS with pre-sliding, D1n, k q (default)", SeedTheta(id.ols, beta)});
      seeds.push_back({"Ceres", SeedTheta(id.ceres, beta)});
    }
    for (const auto& [label, theta0] : seeds) {
      if (!theta0) {
        t.rows.push_back({name, label, "-", "-", "-"});
        continue;
      }
      StudyConfig run = plant;
      SeedControllers(run.controllers, {*theta0});
      const auto runs = RunStudy(run, {"arc"}, false, threads);
      double mu = 0, M = 0;
      for (const auto& r : runs) mu += r.metrics.mu_rad / static_cast<double>(runs.size()), M = std::max(M, r.metrics.max_rad);
      const auto& th = *theta0;
      t.rows.push_back({name, label, fmt::format("[{:.3g}, {:.3g}, {:.3g}, {:.3g}]", th[0], th[1], th[2], th[3]),
                        fmt::format("{:.2e}", mu), fmt::format("{:.2e}", M)});
    }
  }
  return t;
}

Table RefusedTable(const Seed& seed) {
  Table t;
  t.header = {"", "J (kg m^2)", "D_f (N m s/rad)", "f (N m)", "residual rms (N m)", "time (s)"};
  t.rows.push_back({"identification refused: " + seed.refused, "", "", "", "", ""});
  return t;
}

// What ARC's θ1..θ3 = [1/J, D_f/J, f/J] are on this plant's rigid equivalent, per posture,
// and how much of the rigid-body torque J q̈_d + D_f q̇_d + f sgn q̇_d along each reference is
// inertia: the part of the motion that can teach θ̂1 anything.
reports::AdaptationTruth TruthOf(const StudyConfig& c) {
  reports::AdaptationTruth t;
  for (int set = 1; set <= kNumSets; ++set) {
    const Posture posture = SetById(set).posture;
    const PostureLoad load = LoadOf(c.plant, posture);
    const double J = load.inertia_kgm2, D = c.plant.friction.viscous_Nms_rad, f = load.coulomb_Nm;
    t.theta[posture == Posture::A ? 0 : 1] = {1 / J, D / J, f / J};
    const auto reference = MakeTrajectory(c, set);
    double inertia = 0, total = 0;
    const double T = c.plant.sampling.period_s;
    for (long k = 0; static_cast<double>(k) * T <= reference->duration(); ++k) {
      const RefSample r = reference->Evaluate(static_cast<double>(k) * T);
      const double sgn = r.qd > 0 ? 1.0 : r.qd < 0 ? -1.0 : 0.0;
      inertia = std::max(inertia, std::abs(J * r.qdd));
      total = std::max(total, std::abs(J * r.qdd + D * r.qd + f * sgn));
    }
    t.inertia_share[set - 1] = total > 0 ? inertia / total : 0.0;
  }
  return t;
}

std::vector<std::string> Differences(const StudyConfig& c) {
  const PostureLoad a = LoadOf(c.plant, Posture::A), b = LoadOf(c.plant, Posture::B);
  return {
      "**An emulated rig, not the paper's.** Every number of the plant is chosen and documented (plant/README.md); "
      "the paper leaves cylinder, hoses, supply, valve size, spool bandwidth, noise levels and friction dynamics "
      "open. The default `rig` profile adds what limits a real arm and no controller models: flexible links, spool "
      "overlap, hysteresis, slew limit and null offset, a pump/relief/accumulator supply, friction memory and the "
      "hoses' spring. Its free values were calibrated, on an earlier state of the plant, so that ARC with the paper's "
      "gains erred by 1-5e-3 rad, most right after a start from standstill (plant/README.md, calibration); what that "
      "study shows now is in section 3 and in claims 1 and 6, for which it is listed and not counted. The `ideal` "
      "profile is the plant of the first study.",
      "**Truth and model apart.** The controllers and the identification know only the `[model]` table (nominal "
      "geometry, areas, hose volumes, valve size, βe = 1.5 GPa) and the sensors. The tuning's 6 dB margin (twice the "
      "valve flow) changes the plant only, so it tests ARC's and FF-PID's valve inverse as much as PID's gain.",
      fmt::format("**Postures.** A small link model gives J = {:.3f} kg m^2 (A) and {:.3f} (B); the arm's overhang "
                  "loads the swing bearing and raises the Coulomb torque from {:.2f} (A) to {:.2f} N m (B); the axis is "
                  "level. With the paper's identified J/D_f ≈ 15 ms, inertia is a few percent of the torque on these "
                  "references, so the nominal J alone cannot bias DRC in Posture A as the paper reports (claim 5). On "
                  "the rig the links' first mode (the extended Posture B is the softer) and the hoses' load differ "
                  "between the postures; the report shows what DRC makes of it.",
                  a.inertia_kgm2, b.inertia_kgm2, a.coulomb_Nm, b.coulomb_Nm),
      "**Baselines.** The paper's Kp1 = 0.013 cannot be used on any plausible valve (a 0.0045 1/s position loop). "
      "The default study's gains come from one procedure for every family (ARC, PID, FF-PID): CMA-ES over three "
      "gains, the same training plants, budget and robust cost (CVaR 0.9 of Σ(μ + σ + M) over the four sets, with a "
      "penalty per failing plant; controllers/README.md). The one-plant study's come from one grid search per family "
      "on the nominal plant, taken as the worse of it and the plant with twice the valve flow. Claims 3 and 4 (the ranking) are "
      "outcomes of plant and tuning: compare the four studies (on the gentle ideal plant the linear loops sit at "
      "the encoder floor with ARC; on the rig its model compensation and adaptation tell).",
      "**Bounds.** Claim 1 (|e| <= 5e-3 rad) and the projection property gate `--check` on every study (with the "
      "paper's gains too, though the rig was calibrated on that study to it: there the verdict does not count it). "
      "Claim 2 (back to the noise level) does not gate: it holds only on the ideal profile with the first study's "
      "gains, ARC tuned there without a margin, and gating on the one study where it holds would prove nothing. "
      "Elsewhere ARC can stop a count or more off its target: without the dead-band inverse the spool's dead band "
      "and stiction hold it; with it, the hoses' spring at the P2P sets' end point, a static load no law models, "
      "which only the slow θ̂4 adaptation takes up (replayed with the hoses off, the default study's ARC rests at "
      "0.3-0.8 counts in every set; controllers/README.md, \"The dead band\").",
      "**The dead-band inverse.** The paper's valve is a zero-lap 4WRPEH 6 whose spool and sleeve are of servo "
      "quality (Rexroth data sheet RE 29121), a class whose dead band ISO 5598 puts below 3% of the stroke: its "
      "overlap is a tolerance, drawn here from 0-1% of the travel, 0.5% on the nominal plant (plant/README.md, "
      "\"The spool's overlap\"; until issue 37 1% and 0.2-2%, calibrated on the result they judged). The default "
      "study sends every family's command through one dead-band inverse, as a valve amplifier's dead-band jump "
      "(controllers/dead_band.hpp), set as a rig's is at commissioning: to the overlap the identification finds in "
      "the plant's own excitation record (the chambers' flow equations, identification/valve_overlap.hpp), never the "
      "plant's truth. Set to the band's middle instead, a fixed inverse left PID's and PF-PI's M growing 1.55x and "
      "1.9-2.0x from the fifth of plants with the least overlap to the fifth with the most (controllers/README.md, \"The dead "
      "band\"). The paper does not say it used one, so the same study without it, every family tuned so, is shown "
      "beside it, and the verdict compares the two rankings.",
      "**σ.** The paper's σ is computed about the mean absolute error μ, as printed; metrics.csv also gives the signed mean.",
      "**Identification.** The paper's three-column filtered OLS, shown beside the default seed, which adds what a "
      "rig's joint carries: a constant load D1n and a position-dependent one k q (a constant load leaks into the "
      "paper's D_f and f; the hoses are a spring), and the seals' pre-sliding, a Dahl state in place of s(q̇) whose "
      "distance x_c is searched (with s(q̇) the LuGre bristles alias into the inertia: J 18% low at this band). The "
      "excitation stays below a fifth of the links' first mode, which otherwise inflates J (+20% with the first "
      "study's 13 Hz top line; identification/README.md). On data of the model's own structure the estimators are "
      "exact to 0.5% (tests/test_identification.cpp).",
      "**ε and θ bounds.** The paper does not give the smoothing of s(·) or θ_min/θ_max; ε = 0.03 rad/s (ten times "
      "the velocity-estimate noise) and bounds that cover both postures are used, and θ1min also sets the step-1 "
      "robust gain. F_Lds2 = Q_Lds2 = 0 (the linear robust terms satisfy the robust-performance conditions).",
  };
}

// Γ as the controller runs it, with the tuning's two scales.
std::string EffectiveGamma(const ArcParams& a) {
  const Theta gamma = AdaptationGains(a);
  return fmt::format("diag{{{:.3g}}} (gamma × {:.3g}, Γ1..Γ4 × {:.3g} more)", fmt::join(gamma, ", "), a.gamma_scale,
                     a.gamma_mech_scale);
}

}  // namespace

reports::Table GainsTable(const StudyConfig& used, const StudyConfig& nominal, const StudyConfig& paper) {
  const ArcParams &a = used.controllers.Get<ArcParams>("arc"), &pa = paper.controllers.Get<ArcParams>("arc");
  const PidParams &d = used.controllers.Get<PidParams>("pid"), &pd = paper.controllers.Get<PidParams>("pid");
  const FfPidParams &f = used.controllers.Get<FfPidParams>("ffpid"), &pf = paper.controllers.Get<FfPidParams>("ffpid");
  const ArcParams& na = nominal.controllers.Get<ArcParams>("arc");
  const PidParams& nd = nominal.controllers.Get<PidParams>("pid");
  const FfPidParams& nf = nominal.controllers.Get<FfPidParams>("ffpid");
  auto g = [](double v) { return fmt::format("{:.4g}", v); };
  // A gain tuned over the population: the population's value, with the one-plant value beside it.
  auto tuned = [&](double population, double one_plant) {
    return population == one_plant ? g(population) : fmt::format("{} (one plant: {})", g(population), g(one_plant));
  };
  reports::Table t;
  t.header = {"controller", "gain", "paper", "used (default study: tuned over the population)", "unit"};
  // θ1..θ7's units (ArcController's log channels). dθ̂/dt = Γτ: Γi is θ̂i's rate per unit of
  // its adaptation function τi, a different unit for each i.
  const std::string theta_units = "1/(kg m^2), 1/s, rad/s^2, rad/s^2, Pa, Pa m^3/s, Pa m^3/s";
  t.rows = {
      {"ARC, DRC", "k1", g(pa.k1), tuned(a.k1, na.k1), "1/s"},
      {"ARC, DRC", "k2s1", g(pa.k2s1), tuned(a.k2s1, na.k2s1), "1/s"},
      {"ARC, DRC", "k3s1", g(pa.k3s1), tuned(a.k3s1, na.k3s1), "1/s"},
      {"ARC, DRC", "ω1/ω2", "1.05e7", g(a.omega1 / a.omega2), "-"},
      {"ARC", "Γ", "diag{2e-9, 2e-5, 2e-6, 4e-6, 0, 2, 2}", EffectiveGamma(a), "(unit of θ̂i)/s per unit of τi"},
      {"ARC, DRC", "θ_min", "not stated", fmt::format("[{:.3g}]", fmt::join(a.theta_min, ", ")), theta_units},
      {"ARC, DRC", "θ_max", "not stated", fmt::format("[{:.3g}]", fmt::join(a.theta_max, ", ")), theta_units},
      {"ARC, DRC", "θ̂(0)", "[1.25, 68.75, 11.25, 0, 1.5e9, 0, 0]", fmt::format("[{:.4g}] (identified)", fmt::join(a.theta0, ", ")), theta_units},
      {"ARC, DRC", "ε of s(q̇) = tanh(q̇/ε)", "not stated", g(a.sign_smoothing_rad_s), "rad/s"},
      {"PID", "Kp1", "0.013", tuned(d.kp_V_rad, nd.kp_V_rad), "V/rad"},
      {"PID", "Ti1", g(1.2), tuned(d.ti_s, nd.ti_s), "s"},
      {"PID", "Td1", g(0.03), tuned(d.td_s, nd.td_s), "s"},
      {"FF-PID", "Kf", g(pf.kf_m2_rad), g(f.kf_m2_rad), "m^2/rad"},
      {"FF-PID", "Kp2", g(pf.kp_m2_s_rad), tuned(f.kp_m2_s_rad, nf.kp_m2_s_rad), "m^2/(s rad)"},
      {"FF-PID", "Ti2", g(pf.ti_s), tuned(f.ti_s, nf.ti_s), "s"},
      {"FF-PID", "Td2", g(pf.td_s), tuned(f.td_s, nf.td_s), "s"},
  };
  t.rows.push_back({"PID (paper-gains study)", "Kp1 rescaled", "0.013", g(pd.kp_V_rad) + " (same bandwidth as the paper's FF-PID)", "V/rad"});
  // Every other registered controller's table (built in or a plug-in's), with its own defaults.
  StudyConfig rest = used;
  for (const auto& e : Registry()) {
    if (!e.make_table || IsPaperController(e.name)) continue;
    if (ControllerTable* table = rest.controllers.Find(e.table)) {
      GainRows rows(t, ControllerLabel(e) + " (not in the paper)");
      table->visit(rows);
    }
  }
  return t;
}

std::string NotInThePaperNote() {
  // The paper's four were tuned by `hydroarc tune`; any other law brings its own defaults unless
  // `make tune` tuned it too (its table is in population_tuned.toml).
  const toml::table population_tuned = PopulationTunedToml();
  std::string own_defaults;
  for (const auto& e : Registry())
    if (!IsPaperController(e.name) && !population_tuned.at_path(fmt::format("controllers.{}", e.table))) {
      // Appended in two steps: GCC 12's LTO warned (-Wstringop-overflow) on `("" or ", ") + label`.
      if (!own_defaults.empty()) own_defaults += ", ";
      own_defaults += ControllerLabel(e);
    }
  return own_defaults.empty() ? "" : fmt::format("; {} (not in the paper) with its own defaults", own_defaults);
}

namespace {

// Wall time since the start of `hydroarc reproduce`, for the progress lines.
class Stopwatch {
 public:
  double seconds() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point t0_ = Clock::now();
};

// The identification, six studies, the noise floor, the held-out sweep in each dead-band regime, the report.
constexpr std::size_t kSteps = 11;

// The dead-band regimes (issue 37) the report compares, each with the gains `make tune` tuned in
// it; the first is the default study's.
struct DeadBandRegime {
  const char* gains;  ///< the shipped config: its [model] sets the regime, its tables the gains
  const char* label;
  const char* sweep_dir;
};
constexpr DeadBandRegime kRegimes[] = {
    {"population_tuned.toml", "with the inverse", "sweep"},
    {"population_tuned_no_inverse.toml", "without", "sweep_no_inverse"},
};

// The report's six studies. The user's config applies to each; the overlays change the profile
// and the gains (the first study's also its sensors' seed and its identification). The default
// study comes first: every family with its gains tuned over a population of training plants
// (bench/configs/population_tuned.toml, `make tune`); the config's own gains, the grid tuned on
// the nominal plant alone, are a study of their own, so that the overfit stays in view.
struct StudyConfigs {
  StudyConfig tuned;          ///< the default study: the population-tuned gains
  StudyConfig tuned_no_inverse;  ///< the same without the dead-band inverse, tuned so
  StudyConfig nominal_tuned;  ///< the config's own (one-plant) gains
  StudyConfig paper;          ///< the paper's gains
  StudyConfig ideal;          ///< the ideal profile, tuned on it; seeded by its own identification
  StudyConfig first;          ///< the ideal profile with the first study's gains and seed
};

// `seeded` is the user's config with θ̂(0) from the rig's identification, `seed`. Each overlay of
// the rig's plant is seeded again after it is laid: an overlay may ask for the identified overlap
// ([model] valve_overlap_from), and θ̂(0) is the same record's.
StudyConfigs MakeStudyConfigs(const StudyConfig& seeded, const Seed& seed) {
  const auto on_the_rig = [&](const char* file) {
    StudyConfig c = WithShippedConfig(seeded, file);
    ApplySeed(c, seed);
    return c;
  };
  StudyConfigs s;
  s.nominal_tuned = on_the_rig("one_plant.toml");
  s.tuned = on_the_rig("population_tuned.toml");
  s.tuned_no_inverse = on_the_rig(kRegimes[1].gains);
  // The paper's gains and the ideal plant run without the inverse (their files say so), so the
  // families they do not set keep the gains tuned in that regime, not the default's.
  s.paper = WithShippedConfig(s.tuned_no_inverse, "paper_gains.toml");
  s.ideal = WithShippedConfig(s.tuned_no_inverse, "ideal_profile.toml");
  const Seed ideal_seed = SeedFromIdentification(s.ideal);  // the ideal plant's own seed
  SeedControllers(s.ideal.controllers, {ideal_seed.theta0});
  s.first = WithShippedConfig(s.tuned_no_inverse, "ideal_first_study.toml");
  // As that study seeded: the paper's three columns, from the same ideal plant's record.
  SeedControllers(s.first.controllers, {SeedFromIdentification(s.first, ideal_seed.record, "paper").theta0});
  return s;
}

// A study of the report: the config it runs and what the report says of it.
struct PlannedStudy {
  const StudyConfig* config;
  reports::StudyEntry entry;
};

std::vector<PlannedStudy> PlanStudies(const StudyConfigs& s, const std::filesystem::path& out) {
  const std::string& profile = s.nominal_tuned.plant.profile;  // the user's, under no overlay
  const std::vector<std::string> bounds = {"1", "θ"};
  // The last field of each entry, its noise floor, is set once RunNoiseFloors has run it.
  return {
      {&s.tuned, {fmt::format("Default study: {} profile, every family tuned over {} training plants by the same procedure "
                              "(bench/configs/population_tuned.toml){}",
                              profile, kTuningPlants, NotInThePaperNote()),
                  fmt::format("{}, tuned", profile), out / "study", "fig", true, bounds, {}, TruthOf(s.tuned), {}}},
      {&s.tuned_no_inverse,
       {fmt::format("{} profile without the dead-band inverse, every family tuned so by the same procedure "
                    "(bench/configs/population_tuned_no_inverse.toml): the paper's regime", profile),
        fmt::format("{}, tuned, no inverse", profile), out / "study_no_inverse", "noinv", false, bounds, {},
        TruthOf(s.tuned_no_inverse), {}}},
      {&s.nominal_tuned, {fmt::format("{} profile, every family tuned on the nominal plant alone (the one-plant grid, "
                                      "bench/configs/one_plant.toml)", profile),
                          fmt::format("{}, one-plant tuned", profile), out / "study_nominal_tuned", "nominal", false,
                          bounds, {}, TruthOf(s.nominal_tuned), {}}},
      // The rig's free values were calibrated on this study so that ARC errs 1-5e-3 rad, most
      // after a start from standstill: claims 1 and 6 are what it was made to show.
      {&s.paper, {fmt::format("{} profile, the paper's gains (ARC, DRC, PID, FF-PID; the laws the paper did not run "
                              "keep the default study's gains)", profile), fmt::format("{}, paper's gains", profile),
                  out / "study_paper_gains", "paper", false, bounds, {"1", "6"}, TruthOf(s.paper), {}}},
      {&s.ideal, {"Ideal profile, every family tuned on it by the same procedure (bench/configs/ideal_profile.toml)",
                  "ideal, tuned", out / "study_ideal", "ideal", false, bounds, {}, TruthOf(s.ideal), {}}},
      {&s.first, {"Ideal profile, the first study's gains and seed: ARC tuned without a valve-gain margin, θ̂(0) "
                  "from the paper's three-column fit (bench/configs/ideal_first_study.toml)",
                  "ideal, first study's gains", out / "study_ideal_first", "first", false, bounds, {}, TruthOf(s.first), {}}},
  };
}

// The studies as steps first_step, first_step + 1, ... of kSteps.
void RunStudies(const std::vector<PlannedStudy>& plan, std::size_t first_step, unsigned threads, const Stopwatch& clock) {
  for (std::size_t k = 0; k < plan.size(); ++k) {
    fmt::print("[{}/{}] {} ...\n", first_step + k, kSteps, plan[k].entry.title);
    const auto runs = RunStudy(*plan[k].config, ControllerNameList(), true, threads);
    for (const auto& r : runs)
      if (k == 0 || r.divergence.diverged)
        fmt::print("      set {} {:<6} M = {:.2e} rad{}\n", r.set, r.controller, r.metrics.max_rad,
                   r.divergence.diverged ? " DIVERGED: " + r.divergence.reason : "");
    WriteStudyFiles(plan[k].entry.dir, runs, TraceFormat::kNpy, threads);
    fmt::print("      [{:.1f} s]\n", clock.seconds());
  }
}

// The noise floor: a study again with other sensor-noise seeds, metrics only. The spread of
// each metric over the seeds decides which of the report's comparisons on that study are ties.
constexpr int kNoiseSeeds = 16;
void RunNoiseFloor(const StudyConfig& study, const std::filesystem::path& file, unsigned threads) {
  std::string csv = "seed,set,controller,mu_rad,max_rad,sigma_rad\n";
  for (int k = 0; k < kNoiseSeeds; ++k) {
    StudyConfig c = study;
    c.plant.sensors.seed = study.plant.sensors.seed + k;
    for (const RunResult& r : RunStudy(c, ControllerNameList(), false, threads))
      csv += fmt::format("{},{},{},{:.9e},{:.9e},{:.9e}\n", c.plant.sensors.seed, r.set, r.controller,
                         r.metrics.mu_rad, r.metrics.max_rad, r.metrics.sigma_rad);
  }
  WriteFileAtomically(file, [&](std::ostream& os) { os << csv; });
}

// Every study's noise floor: the default study's in noise_floor/metrics.csv, each other's in
// noise_floor/<its directory>.csv (its PlannedStudy entry names the file for the report).
void RunNoiseFloors(std::vector<PlannedStudy>& plan, const std::filesystem::path& default_file, std::size_t step,
                    unsigned threads, const Stopwatch& clock) {
  fmt::print("[{}/{}] noise floor: every study with {} sensor-noise seeds ...\n", step, kSteps, kNoiseSeeds);
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const std::filesystem::path file =
        k == 0 ? default_file : default_file.parent_path() / (plan[k].entry.dir.filename().string() + ".csv");
    RunNoiseFloor(*plan[k].config, file, threads);
    plan[k].entry.noise_floor = file;
  }
  fmt::print("      [{:.1f} s]\n", clock.seconds());
}

// The population: the same pipeline on plants drawn from the shipped ranges, the gains of the
// default study, no retuning, with a seed no tuning used (held-out plants). `as_given` is the
// user's config before the rig's seed: each plant is identified on itself.
void RunHeldOutSweep(const StudyConfig& as_given, const DeadBandRegime& regime, std::size_t plants,
                     const std::filesystem::path& dir, std::size_t step, unsigned threads, const Stopwatch& clock) {
  const StudyConfig swept = WithShippedConfig(as_given, regime.gains);
  fmt::print("[{}/{}] {} held-out plants (seed {}) drawn from bench/configs/sweep_ranges.toml (hydroarc sweep), {} ...\n",
             step, kSteps, plants, kHeldOutSeed, regime.label);
  const SweepSpec spec = MakeSweepSpecFromFile(swept, "", kHeldOutSeed, plants);
  RunSweep(spec, {threads, {}, false}, dir);
  fmt::print("      [{:.1f} s]\n", clock.seconds());
}

// The valve's part of the identification: the overlap its flow equations give, and what it seeds.
std::string ValveNote(const IdentificationSummary& s, const StudyConfig& tuned) {
  if (!s.valve) return fmt::format(" The valve's flow fit was refused ({}): the inverse keeps the data sheet's overlap.", s.valve_refused);
  return fmt::format(
      " The same record's chamber flow equations (identification/valve_overlap.hpp) give the spool's overlap "
      "{:.3f} % of the travel (the plant's {:.3f} %; null offset {:+.3f} %); {}.",
      100 * s.valve->overlap, 100 * s.truth_overlap, 100 * s.valve->null_offset,
      tuned.model.valve_overlap_from == "identification"
          ? fmt::format("it sets the default study's dead-band inverse, o = {:.3f} %, for every family", 100 * tuned.model.valve_overlap)
          : fmt::format("the default study's inverse keeps the data sheet's o = {:.3f} %", 100 * tuned.model.valve_overlap));
}

std::string IdentificationNote(const ExcitationParams& id, const Seed& seed, const StudyConfig& ideal,
                               const StudyConfig& tuned) {
  if (!seed.identified)
    return fmt::format("**The identification was refused: {}.** ARC and DRC start from the config's θ̂(0) = [{:.4g}] "
                       "(controllers.arc.theta0).", seed.refused, fmt::join(seed.theta0, ", "));
  return ValveNote(*seed.identified, tuned).insert(0, fmt::format(
      "Excitation: {} s of a sum of sines ({} Hz) on a weak centring loop, recorded through the sensors. Filter "
      "ωn = {} rad/s, ξ = {}. Condition number of the column-scaled regressor {:.2f}. Ceres: {}, torque offset D1n = "
      "{:.3f} ± {:.3f} N m. θ̂(0) = [1/J, D_f/J, f/J, D1n/J, βe, 0, 0] from the default OLS (pre-sliding, D1n, k q) seeds "
      "ARC and DRC; PID and FF-PID use no model parameter. Record: `identification/record.csv`. The ideal profile's studies are seeded from an "
      "identification on the ideal plant: θ̂(0) = [{:.4g}].",
      id.duration_s, fmt::join(id.frequencies_Hz, ", "), id.filter_wn_rad_s, id.filter_xi,
      seed.identified->ols.condition_number, seed.identified->ceres.termination, seed.identified->ceres.offset_Nm,
      seed.identified->ceres.se_offset, fmt::join(ideal.controllers.Get<ArcParams>("arc").theta0, ", ")));
}

// Everything the report is written from (the runs' files are read back by reports/). Not only
// tables: the seed table runs ARC once more from each θ̂(0). `sweep_dir` is empty without a sweep.
reports::ReportInputs ReportInputsOf(const StudyConfig& as_given, const Seed& seed, const StudyConfigs& s,
                                     const std::vector<PlannedStudy>& plan, const std::filesystem::path& noise_file,
                                     const std::filesystem::path& sweep_dir, const std::filesystem::path& out_dir,
                                     unsigned threads) {
  const StudyConfig& tuned = s.tuned;
  reports::ReportInputs in;
  in.commit = HYDROARC_COMMIT;
  in.date = UtcNow();
  in.config_digest = Fnv1aHex(ToToml(tuned, false));  // values only: a doc edit leaves it
  in.seed = fmt::format("{}", tuned.plant.sensors.seed);
  in.profile = ProfileNote(tuned.plant);
  in.plant = PlantTable(tuned.plant);
  in.gains = GainsTable(tuned, s.nominal_tuned, s.paper);
  in.identification = seed.identified ? IdentificationTableOf(*seed.identified) : RefusedTable(seed);
  // The default study's gains (its θ̂(0) as the config gives it, for the table's first row):
  // the table's default row is then the default study's ARC.
  in.seeds = SeedTable(WithPopulationTunedGains(as_given), seed, threads);
  in.identification_note = IdentificationNote(as_given.identification, seed, s.ideal, s.tuned);
  for (const PlannedStudy& p : plan) in.studies.push_back(p.entry);
  in.claim_context.encoder_resolution_rad = tuned.plant.sensors.angle_resolution_rad;
  in.claim_context.theta_min = tuned.controllers.Get<ArcParams>("arc").theta_min;
  in.claim_context.theta_max = tuned.controllers.Get<ArcParams>("arc").theta_max;
  if (tuned.plant.links.axis_tilt_rad == 0)
    in.claim_context.no_posture_bias_mechanism =
        "not testable: the swing axis is level, so gravity loads neither posture, and inertia is a few percent of the "
        "torque on these references; nothing here biases DRC in one posture";
  in.noise_floor = noise_file;
  if (const char* spread = ShippedConfigText("tuning_spread.csv"); *spread) {  // make tune-spread measured it
    in.tuning_spread = out_dir / "tuning_spread.csv";
    WriteFileAtomically(in.tuning_spread, [&](std::ostream& os) { os << spread; });
  } else {
    std::filesystem::remove(out_dir / "tuning_spread.csv");  // an earlier build's, into the same --out
  }
  in.differences = Differences(tuned);
  if (!sweep_dir.empty()) {
    in.sweep_dir = sweep_dir;
    std::string plugins;
    for (const auto& p : LoadedPlugins()) plugins += " --plugin " + p;
    in.sweep_replay = fmt::format("build/bin/hydroarc run --sweep {}{}", sweep_dir.string(), plugins);
    in.sweep_note = fmt::format(
        "**Held-out plants.** These plants are drawn with seed {}; the gains of every family were tuned on plants "
        "0-{} of seed {} (`make tune`, bench/configs/population_tuned.toml), so no plant here chose the gains "
        "(plant k of a seed is the same plant in `hydroarc sweep` and `hydroarc tune`). The identification that "
        "seeds ARC and DRC runs on each plant itself, as on a fleet.",
        kHeldOutSeed, kTuningPlants - 1, kTuningSeed);
    for (const DeadBandRegime& r : kRegimes) in.regimes.push_back({r.label, out_dir / r.sweep_dir});
  }
  return in;
}

void PrintClaims(const reports::ReportResult& rep, const std::vector<PlannedStudy>& plan) {
  std::vector<std::string> labels;
  for (const auto& p : plan) labels.push_back(p.entry.label);
  fmt::print("the paper's claims ({}):\n", fmt::join(labels, " | "));
  for (std::size_t i = 0; i < rep.claims.front().size(); ++i) {
    std::string verdicts;
    for (const auto& study : rep.claims)
      verdicts += fmt::format("{:<5} ", study[i].outcome == reports::Outcome::kFail ? "FAIL"
                                        : study[i].outcome == reports::Outcome::kNotTestable ? "n/t"
                                                                                               : reports::OutcomeName(study[i].outcome));
    fmt::print("      {:<4} {} {}\n", rep.claims.front()[i].id, verdicts, rep.claims.front()[i].text);
  }
  fmt::print("report: {}\n", rep.report.string());
}

}  // namespace

int Reproduce(const std::vector<std::string>& config_paths, const std::filesystem::path& out, bool check,
              unsigned threads, std::size_t sweep_plants) {
  const Stopwatch clock;
  StudyConfig seeded = LoadStudyConfig(config_paths);  // θ̂(0) from the rig's identification, once it has run

  fmt::print("[1/{}] identification on the emulated plant ({} profile, Posture B) ...\n", kSteps, seeded.plant.profile);
  const Seed seed = SeedFromIdentification(seeded);
  if (seed.record) WriteRecordCsv(out / "identification" / "record.csv", *seed.record);
  const StudyConfig as_given = seeded;  // the config's own θ̂(0): the seed table's and the held-out sweep's base
  ApplySeed(seeded, seed);
  if (seed.identified) {
    const IdentificationSummary& id = *seed.identified;
    WriteFileAtomically(out / "identification" / "identified.toml", [&](std::ostream& os) { os << IdentifiedToml(id); });
    fmt::print("      J = {:.4f}, D_f = {:.3f}, f = {:.3f} (truth {:.4f}, {:.3f}, {:.3f})   [{:.1f} s]\n", id.ols.J,
               id.ols.D, id.ols.f, id.truth.J, id.truth.D, id.truth.f, clock.seconds());
  } else {
    fmt::print("      refused: {}; θ̂(0) from the config   [{:.1f} s]\n", seed.refused, clock.seconds());
  }

  const StudyConfigs studies = MakeStudyConfigs(seeded, seed);
  std::vector<PlannedStudy> plan = PlanStudies(studies, out);
  if (plan.size() + 3 + std::size(kRegimes) != kSteps) throw std::logic_error("Reproduce: the steps' count does not match the studies'");
  const std::filesystem::path noise_file = out / "noise_floor" / "metrics.csv";
  const std::filesystem::path sweep_dir = sweep_plants > 0 ? out / kRegimes[0].sweep_dir : std::filesystem::path();
  RunStudies(plan, 2, threads, clock);
  RunNoiseFloors(plan, noise_file, kSteps - 1 - std::size(kRegimes), threads, clock);
  for (std::size_t k = 0; k < std::size(kRegimes) && sweep_plants > 0; ++k)
    RunHeldOutSweep(as_given, kRegimes[k], sweep_plants, out / kRegimes[k].sweep_dir, kSteps - std::size(kRegimes) + k,
                    threads, clock);

  fmt::print("[{}/{}] report and figures (gnuplot) ...\n", kSteps, kSteps);
  const reports::ReportResult rep =
      reports::WriteReport(ReportInputsOf(as_given, seed, studies, plan, noise_file, sweep_dir, out, threads), out);
  fmt::print("      [{:.1f} s]\n", clock.seconds());
  PrintClaims(rep, plan);
  if (check && !rep.gating_ok()) {
    for (const auto& f : rep.gate_failures) fmt::print(stderr, "hydroarc: {}\n", f);
    return 1;
  }
  return 0;
}

}  // namespace hydroarc

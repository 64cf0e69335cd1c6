#include "hydroarc/reports/report.hpp"
#include "hydroarc/reports/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <tuple>
#include <stdexcept>

#include <fmt/format.h>

#include "hydroarc/reports/figures.hpp"
#include "verdict.hpp"

namespace hydroarc::reports {

namespace {

// One μ, M or σ table: sets as rows, controllers as columns, the best of each set in bold and,
// with a noise floor, every value tied with it (inside the noise) in bold too, marked "(tie)".
std::string MetricTable(const StudyData& s, double MetricsRow::*field, Metric metric, const NoiseFloor& noise,
                        int* tied_sets) {
  Table t;
  t.header = {"set"};
  for (const auto& c : s.controllers) t.header.push_back(s.labels(c));
  for (int set = 1; set <= 4; ++set) {
    std::vector<std::string> row = {SetTitle(s, set, true)};
    // The smallest finite value (a NaN is never best, nor does it hide the best).
    std::string best_c = s.controllers.front();
    for (const auto& c : s.controllers)
      if (std::isnan(s.At(set, best_c).*field) || s.At(set, c).*field < s.At(set, best_c).*field) best_c = c;
    const double best = s.At(set, best_c).*field;
    std::vector<bool> bold;
    for (const auto& c : s.controllers)
      bold.push_back(c == best_c || noise.Compare(set, c, s.At(set, c).*field, best_c, best, metric) == 0);
    const bool tie = std::count(bold.begin(), bold.end(), true) > 1;
    *tied_sets += tie;
    for (std::size_t i = 0; i < s.controllers.size(); ++i) {
      const MetricsRow& m = s.At(set, s.controllers[i]);
      std::string v = fmt::format("{:.2e}", m.*field);
      if (m.status != "ok") v += " (diverged)";
      if (m.limit_cycle) v += " (limit cycle)";
      row.push_back(bold[i] ? "**" + v + "**" + (tie ? " (tie)" : "") : v);
    }
    t.rows.push_back(row);
  }
  return MarkdownTable(t);
}

// "Limit cycles: none." or every run that holds one, with its line.
std::string LimitCycles(const StudyData& s) {
  std::string list;
  for (const MetricsRow& m : s.metrics)
    if (m.limit_cycle)
      list += fmt::format("{}{} in {} ({:.0f} Hz, {:.1e} rad)", list.empty() ? "" : "; ", s.labels(m.controller),
                          SetTitle(s, m.set, true), m.oscillation_Hz, m.oscillation_amp_rad);
  return "**Limit cycles** (a sustained line of e between 7 and 250 Hz, not a divergence): " +
         (list.empty() ? std::string("none.") : list + ".") + "\n\n";
}

std::string OutcomeCell(const Claim& c) {
  return c.outcome == Outcome::kFail ? "**fail**" : OutcomeName(c.outcome);
}

bool Gates(const StudyEntry& s, const Claim& c) {
  return c.gating && std::find(s.gates.begin(), s.gates.end(), c.id) != s.gates.end();
}

// One row per claim; per study its measurement and verdict ("gate" where it gates there).
std::string ClaimsTable(const std::vector<StudyEntry>& studies, const std::vector<std::vector<Claim>>& claims) {
  Table t;
  t.header = {"#", "the paper claims", "claimed"};
  for (const auto& s : studies) {
    t.header.push_back("measured, " + s.label);
    t.header.push_back("");
  }
  for (std::size_t i = 0; i < claims.front().size(); ++i) {
    const Claim& c = claims.front()[i];
    std::vector<std::string> row = {c.id, c.text, c.claimed};
    for (std::size_t k = 0; k < studies.size(); ++k) {
      const Claim& m = claims[k][i];
      row.push_back(m.measured);
      row.push_back(OutcomeCell(m) + (Gates(studies[k], m) ? " (gate)" : "") +
                    (studies[k].CalibratedFor(m.id) ? " (calibrated: not evidence)" : ""));
    }
    t.rows.push_back(row);
  }
  return MarkdownTable(t);
}

std::string Figure(const std::string& name, const std::string& caption) {
  return fmt::format("![{}](figures/{}.png)\n\n*{}* ([SVG](figures/{}.svg), [data](figures/{}.csv))\n\n", caption,
                     name, caption, name, name);
}

}  // namespace

std::string SciOrDiverged(double v) { return std::isfinite(v) ? fmt::format("{:.2e}", v) : "diverged"; }

std::string MarkdownTable(const Table& t) {
  auto esc = [](std::string s) {
    for (std::size_t p = 0; (p = s.find('|', p)) != std::string::npos; p += 2) s.replace(p, 1, "\\|");
    return s;
  };
  std::string out = "|";
  for (const auto& h : t.header) out += fmt::format(" {} |", esc(h));
  out += "\n|";
  for (std::size_t i = 0; i < t.header.size(); ++i) out += "---|";
  out += "\n";
  for (const auto& r : t.rows) {
    out += "|";
    for (const auto& c : r) out += fmt::format(" {} |", esc(c));
    out += "\n";
  }
  return out + "\n";
}

namespace {

// Section 1: what was run, the plant, the gains.
std::string RunSection(const ReportInputs& in) {
  std::string md;
  md += "## 1. What was run\n\n";
  Table run = {{"item", "value"},
               {{"commit", in.commit}, {"date", in.date}, {"config digest (FNV-1a of the effective values)", in.config_digest},
                {"sensor-noise seed", in.seed}}};
  for (const StudyEntry& e : in.studies) run.rows.push_back({"study", e.title});
  md += MarkdownTable(run);
  md += in.profile + "\n\n";
  md += "Key parameters of the emulated plant (every parameter, with its source, is in `plant/README.md` and `hydroarc config`):\n\n";
  md += MarkdownTable(in.plant);
  md += "Controller gains, the paper's and those of the default study:\n\n";
  md += MarkdownTable(in.gains);
  return md;
}

// Section 2: the identification and what its seed does.
std::string IdentificationSection(const ReportInputs& in) {
  std::string md;
  md += "## 2. Identification (Posture B)\n\n";
  md += MarkdownTable(in.identification);
  md += in.identification_note + "\n\n";
  if (!in.seeds.rows.empty()) {
    md += "What the seed does to ARC (the default study's gains; μ the mean over Sets 1-4, M the largest):\n\n";
    md += MarkdownTable(in.seeds);
  }
  return md;
}

// Section 3: μ, M and σ of every study, ties inside the noise floor marked, Figures 8-10.
std::string MetricsSection(const ReportInputs& in, const std::vector<StudyData>& data,
                           const std::vector<NoiseFloor>& floors) {
  const NoiseFloor& noise = floors.front();
  std::string own;  // the other studies' own floors, by file
  for (std::size_t k = 1; k < in.studies.size(); ++k)
    if (!in.studies[k].noise_floor.empty())
      own += fmt::format("{}`noise_floor/{}`", own.empty() ? "" : ", ", in.studies[k].noise_floor.filename().string());
  std::string md;
  md += "## 3. Mean, maximum and standard deviation of the tracking error (Figures 8-10)\n\n";
  md += "Best of each set in bold. σ is taken as the paper prints it, about the mean *absolute* error μ.";
  if (noise.empty())
    md += " No noise floor was measured: every difference counts.\n\n";
  else {
    auto range = [&](Metric m) {
      const NoiseFloor::Range r = noise.RelativeRange(m);
      return fmt::format("{:.2g}-{:.2g}%", 100 * r.smallest, 100 * r.largest);
    };
    md += fmt::format(
        " **Noise floor**: the default study run with {} sensor-noise seeds (`noise_floor/metrics.csv`) gives each "
        "metric's seed-only spread, per set and controller: its relative standard deviation lies in {} for μ, {} for "
        "M and {} for σ. Two values whose difference lies within twice the standard deviation of the difference (each "
        "value's own spread) are tied: every value tied with the best is bold and marked (tie). Where a spread is a "
        "small fraction of a percent, a difference the tables' three digits do not show can lie beyond it and count. "
        "{}\n\n",
        noise.seeds(), range(Metric::kMu), range(Metric::kMax), range(Metric::kSigma),
        own.empty() ? "The other studies, run with one seed, use the same relative spreads."
                    : fmt::format("The other studies are rerun with as many seeds ({}), and each study's tables and "
                                  "claims use its own spreads.", own));
  }
  const std::tuple<const char*, double MetricsRow::*, Metric> tables[] = {
      {"μ = mean |e| (rad)", &MetricsRow::mu, Metric::kMu},
      {"M = max |e| (rad)", &MetricsRow::max, Metric::kMax},
      {"σ (rad)", &MetricsRow::sigma, Metric::kSigma}};
  for (std::size_t k = 0; k < data.size(); ++k) {
    const StudyEntry& e = in.studies[k];
    md += "### " + e.title + "\n\n";
    int tied = 0;
    for (const auto& [title, field, metric] : tables)
      md += fmt::format("**{}**\n\n", title) + MetricTable(data[k], field, metric, floors[k], &tied);
    if (!floors[k].empty()) md += fmt::format("Best tied with another inside the noise floor: {} of 12 set-metric cells.\n\n", tied);
    md += LimitCycles(data[k]);
    const std::string p = e.figure_prefix;
    if (k == 0)
      md += Figure(p + "_mu", "Figure 8 redrawn: μ per set and controller") +
            Figure(p + "_max", "Figure 9 redrawn: M per set and controller") +
            Figure(p + "_sigma", "Figure 10 redrawn: σ per set and controller");
    else
      md += Figure(p + "_mu", "μ, " + e.label) + Figure(p + "_max", "M, " + e.label) +
            Figure(p + "_sigma", "σ, " + e.label);
  }
  return md;
}

// Section 4: the default study's figures (the paper's Figures 4-7 and 11-13, θ̂, the hydraulics).
std::string FiguresSection(const ReportInputs& in, const StudyData& default_study) {
  std::string md;
  const std::string p0 = in.studies.front().figure_prefix;
  md += "## 4. Tracking errors, ARC's error, feedforward and feedback, θ̂ (" + in.studies.front().label + ")\n\n";
  for (int set = 1; set <= 4; ++set)
    md += Figure(fmt::format("{}_error_set{}", p0, set),
                 fmt::format("Figure {} redrawn: {}, reference above, every controller's error below on one scale", set + 3,
                             SetTitle(default_study, set, true)));
  md += Figure(p0 + "_arc_error", "Figure 13 redrawn: ARC's error per set; dashed lines at +-1 encoder count");
  md += Figure(p0 + "_ff_fb_p2p", "Figure 11 redrawn: feedforward and feedback parts of ARC (Q_Lda, Q_Lds) and FF-PID (Kf q̇_d, PID), Set 2");
  md += Figure(p0 + "_ff_fb_sine", "Figure 12 redrawn: the same for the sine, Set 4");
  md += Figure(p0 + "_theta", "ARC's θ̂ in Sets 1-4 (θ5 = βe is not adapted: Γ5 = 0); dotted: the plant's rigid-"
                              "equivalent value in Posture A (red) and B (blue); dashed: the projection's bounds");
  md += Figure(p0 + "_hydraulics_a", "Set 1 (P2P, Posture A): chamber and supply pressures, valve command and spool "
                                     "position of ARC (left) and PID (right)");
  md += Figure(p0 + "_hydraulics_b", "Set 2 (P2P, Posture B): the same");
  return md;
}

// Section 5: each claim on every study.
std::string ClaimsSection(const ReportInputs& in, const std::vector<std::vector<Claim>>& claims) {
  std::string md;
  md += "## 5. The paper's claims\n\n";
  md += "Each claim on every study. A verdict marked *(gate)* is a bound (or the projection property) that "
        "`hydroarc reproduce --check` holds on that study: it exits non-zero when one fails. The comparisons depend "
        "on how the baselines are tuned and on the plant; they are findings and do not gate. Which bound gates where "
        "is in section 6 (Bounds).\n\n";
  md += ClaimsTable(in.studies, claims);
  return md;
}

// Section 6: what differs from the paper, and why.
std::string DifferencesSection(const ReportInputs& in) {
  std::string md;
  md += "## 6. What differs from the paper, and why\n\n";
  for (const auto& d : in.differences) md += "- " + d + "\n";
  md += "\n";
  return md;
}

}  // namespace

ReportResult WriteReport(const ReportInputs& in, const std::filesystem::path& out_dir) {
  if (in.studies.empty()) throw std::invalid_argument("WriteReport: no study given");
  std::vector<StudyData> data;
  for (const StudyEntry& e : in.studies) data.push_back(ReadStudy(e.dir));
  const auto fig_dir = out_dir / "figures";
  for (std::size_t k = 0; k < data.size(); ++k) {
    const FigureContext fc{in.claim_context.encoder_resolution_rad, in.claim_context.theta_min,
                           in.claim_context.theta_max, in.studies[k].truth};
    DrawStudyFigures(data[k], fig_dir, in.studies[k].figure_prefix, in.studies[k].label, in.studies[k].all_figures, fc);
  }

  ClaimContext ctx = in.claim_context;
  if (!in.noise_floor.empty()) ctx.noise = NoiseFloor::Read(in.noise_floor);
  // Each study's ties from its own seeds where it has them: the default study's spreads need
  // not be another gain set's or another plant's.
  std::vector<NoiseFloor> floors;
  for (const StudyEntry& e : in.studies) floors.push_back(e.noise_floor.empty() ? ctx.noise : NoiseFloor::Read(e.noise_floor));
  ReportResult r;
  for (std::size_t k = 0; k < data.size(); ++k) {
    ctx.noise = floors[k];
    ctx.truth = in.studies[k].truth;
    r.claims.push_back(EvaluateClaims(data[k], ctx));
    for (const Claim& c : r.claims.back())
      if (!c.pass && Gates(in.studies[k], c))
        r.gate_failures.push_back(fmt::format("claim {} on {}: {} (claimed {}; measured {})", c.id, in.studies[k].label,
                                              c.text, c.claimed, c.measured));
  }

  std::optional<SweepData> sweep;
  std::optional<SweepSummary> summary;
  const NoiseFloor& default_floor = floors.front();  // the sweep runs the default study's gains
  if (!in.sweep_dir.empty()) sweep = ReadSweep(in.sweep_dir), summary = Summarise(*sweep, default_floor);

  std::string md;
  md += "# hydroarc: the comparative study of Xia et al. (2022) on an emulated hydraulic swing joint\n\n";
  md += "Adaptive robust control (ARC), deterministic robust control (DRC = ARC with Γ = 0), PID and feedforward PID "
        "track a point-to-point S-curve and a sine with the arm in two postures (Sets 1-4 of the paper's Table 1). "
        "Errors are e = q_measured - q_d over the whole run, in rad.\n\n";
  md += VerdictSection(in, r.claims, sweep ? &*sweep : nullptr, summary ? &*summary : nullptr);
  md += RunSection(in);
  md += IdentificationSection(in);
  md += MetricsSection(in, data, floors);
  md += FiguresSection(in, data.front());
  md += ClaimsSection(in, r.claims);
  md += DifferencesSection(in);

  if (sweep) {
    md += fmt::format("## 7. Across {} plants\n\n", summary->plants);
    if (!in.sweep_note.empty()) md += in.sweep_note + "\n\n";
    md += SweepSection(*sweep, *summary, out_dir / "figures", in.sweep_replay);
  }

  const auto path = out_dir / "REPORT.md";
  WriteTextAtomically(path, md);
  r.report = path;
  return r;
}

}  // namespace hydroarc::reports

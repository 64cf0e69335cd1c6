#include "hydroarc/reports/report.hpp"
#include "hydroarc/reports/sweep.hpp"

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "hydroarc/reports/figures.hpp"

namespace hydroarc::reports {

namespace {

// One μ, M or σ table: sets as rows, controllers as columns, the best of each set in bold.
std::string MetricTable(const StudyData& s, double MetricsRow::*field) {
  Table t;
  t.header = {"set"};
  for (const auto& c : s.controllers) t.header.push_back(s.labels(c));
  for (int set = 1; set <= 4; ++set) {
    std::vector<std::string> row = {SetTitle(s, set, true)};
    double best = 1e300;
    for (const auto& c : s.controllers) best = std::min(best, s.At(set, c).*field);
    for (const auto& c : s.controllers) {
      const MetricsRow& m = s.At(set, c);
      std::string v = fmt::format("{:.2e}", m.*field);
      if (m.status != "ok") v += " (diverged)";
      row.push_back(m.*field == best ? "**" + v + "**" : v);
    }
    t.rows.push_back(row);
  }
  return MarkdownTable(t);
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
      row.push_back(std::string(m.pass ? "pass" : "**fail**") + (Gates(studies[k], m) ? " (gate)" : ""));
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

ReportResult WriteReport(const ReportInputs& in, const std::filesystem::path& out_dir) {
  if (in.studies.empty()) throw std::invalid_argument("WriteReport: no study given");
  std::vector<StudyData> data;
  for (const StudyEntry& e : in.studies) data.push_back(ReadStudy(e.dir));
  const StudyData& s = data.front();
  const auto fig_dir = out_dir / "figures";
  const double enc = in.claim_context.encoder_resolution_rad;
  for (std::size_t k = 0; k < data.size(); ++k)
    DrawStudyFigures(data[k], fig_dir, in.studies[k].figure_prefix, in.studies[k].label, in.studies[k].all_figures, enc);

  ReportResult r;
  for (std::size_t k = 0; k < data.size(); ++k) {
    r.claims.push_back(EvaluateClaims(data[k], in.claim_context));
    for (const Claim& c : r.claims.back())
      if (!c.pass && Gates(in.studies[k], c))
        r.gate_failures.push_back(fmt::format("claim {} on {}: {} (claimed {}; measured {})", c.id, in.studies[k].label,
                                              c.text, c.claimed, c.measured));
  }

  std::string md;
  md += "# hydroarc: the comparative study of Xia et al. (2022) on an emulated hydraulic swing joint\n\n";
  md += "Adaptive robust control (ARC), deterministic robust control (DRC = ARC with Γ = 0), PID and feedforward PID "
        "track a point-to-point S-curve and a sine with the arm in two postures (Sets 1-4 of the paper's Table 1). "
        "Errors are e = q_measured - q_d over the whole run, in rad.\n\n";
  md += "## 1. What was run\n\n";
  Table run = {{"item", "value"},
               {{"commit", in.commit}, {"date", in.date}, {"config digest (FNV-1a of the effective values)", in.config_digest},
                {"sensor-noise seed", in.seed}}};
  for (const StudyEntry& e : in.studies) run.rows.push_back({"study", e.title});
  md += MarkdownTable(run);
  md += in.profile + "\n\n";
  md += "Key parameters of the emulated plant (all of them, with sources: `plant/README.md`, `hydroarc config`):\n\n";
  md += MarkdownTable(in.plant);
  md += "Controller gains, the paper's and those of the default study:\n\n";
  md += MarkdownTable(in.gains);

  md += "## 2. Identification (Posture B)\n\n";
  md += MarkdownTable(in.identification);
  md += in.identification_note + "\n\n";
  if (!in.seeds.rows.empty()) {
    md += "What the seed does to ARC (tuned gains; μ the mean over Sets 1-4, M the largest):\n\n";
    md += MarkdownTable(in.seeds);
  }

  md += "## 3. Mean, maximum and standard deviation of the tracking error (Figures 8-10)\n\n";
  md += "Best of each set in bold. σ is taken as the paper prints it, about the mean *absolute* error μ.\n\n";
  const std::pair<const char*, double MetricsRow::*> tables[] = {
      {"μ = mean |e| (rad)", &MetricsRow::mu}, {"M = max |e| (rad)", &MetricsRow::max}, {"σ (rad)", &MetricsRow::sigma}};
  for (std::size_t k = 0; k < data.size(); ++k) {
    const StudyEntry& e = in.studies[k];
    md += "### " + e.title + "\n\n";
    for (const auto& [title, field] : tables) md += fmt::format("**{}**\n\n", title) + MetricTable(data[k], field);
    const std::string p = e.figure_prefix;
    if (k == 0)
      md += Figure(p + "_mu", "Figure 8 redrawn: μ per set and controller") +
            Figure(p + "_max", "Figure 9 redrawn: M per set and controller") +
            Figure(p + "_sigma", "Figure 10 redrawn: σ per set and controller");
    else
      md += Figure(p + "_mu", "μ, " + e.label) + Figure(p + "_max", "M, " + e.label);
  }

  const std::string p0 = in.studies.front().figure_prefix;
  md += "## 4. Tracking errors, ARC's error, feedforward and feedback, θ̂ (" + in.studies.front().label + ")\n\n";
  for (int set = 1; set <= 4; ++set)
    md += Figure(fmt::format("{}_error_set{}", p0, set),
                 fmt::format("Figure {} redrawn: {}, reference above, every controller's error below on one scale", set + 3,
                             SetTitle(s, set, true)));
  md += Figure(p0 + "_arc_error", "Figure 13 redrawn: ARC's error per set; dashed lines at +-1 encoder count");
  md += Figure(p0 + "_ff_fb_p2p", "Figure 11 redrawn: feedforward and feedback parts of ARC (Q_Lda, Q_Lds) and FF-PID (Kf q̇_d, PID), Set 2");
  md += Figure(p0 + "_ff_fb_sine", "Figure 12 redrawn: the same for the sine, Set 4");
  md += Figure(p0 + "_theta", "ARC's θ̂ in Sets 1-4 (θ5 = βe is not adapted: Γ5 = 0)");

  md += "## 5. The paper's claims\n\n";
  md += "Each claim on every study. A verdict marked *(gate)* is a bound (or the projection property) that "
        "`hydroarc reproduce --check` holds on that study: it exits non-zero when one fails. The comparisons depend "
        "on how the baselines are tuned and on the plant; they are findings and do not gate. Which bound gates where "
        "is in section 6 (Bounds).\n\n";
  md += ClaimsTable(in.studies, r.claims);

  md += "## 6. What differs from the paper, and why\n\n";
  for (const auto& d : in.differences) md += "- " + d + "\n";
  md += "\n";

  if (!in.sweep_dir.empty()) {
    const SweepData sweep = ReadSweep(in.sweep_dir);
    const SweepSummary summary = Summarise(sweep);
    md += fmt::format("## 7. Across {} plants\n\n", summary.plants);
    if (!in.sweep_note.empty()) md += in.sweep_note + "\n\n";
    md += SweepSection(sweep, summary, out_dir / "figures", in.sweep_replay);
  }

  const auto path = out_dir / "REPORT.md";
  WriteTextAtomically(path, md);
  r.report = path;
  return r;
}

}  // namespace hydroarc::reports

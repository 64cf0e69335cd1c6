#include "verdict.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace hydroarc::reports {

namespace {

// The reading of one claim. The rules, in order:
//   - not testable on every study that counts: "not testable on this plant";
//   - a pass rate over the held-out plants (the claims that metrics decide): reproduced when
//     its Wilson interval lies above 90% and every counted study passes; not reproduced when
//     it lies below 10% and no counted study passes; else "reproduced on x% of plants";
//   - the studies alone: every counted one passes, none does, or some.
// A study that was calibrated to show the claim (StudyEntry::circular) is shown, not counted.
struct Reading {
  std::string verdict, evidence;
};

Reading Read(const ReportInputs& in, const std::vector<std::vector<Claim>>& claims, std::size_t i, const ClaimRate* rate) {
  int counted = 0, pass = 0, tie = 0, untestable = 0;
  std::string evidence, passing;
  for (std::size_t k = 0; k < in.studies.size(); ++k) {
    const Claim& c = claims[k][i];
    const StudyEntry& s = in.studies[k];
    const bool circular = s.CalibratedFor(c.id);
    evidence += fmt::format("{}{}: {}{}", evidence.empty() ? "" : "; ", s.label, OutcomeName(c.outcome),
                            circular ? " (calibrated on it: not counted)" : "");
    if (circular) continue;
    ++counted;
    pass += c.outcome == Outcome::kPass;
    tie += c.outcome == Outcome::kTie;
    untestable += c.outcome == Outcome::kNotTestable;
    if (c.outcome == Outcome::kPass) passing += (passing.empty() ? "" : ", ") + s.label;
  }
  Reading r;
  if (rate && rate->plants)
    evidence += fmt::format("; held-out plants: {} of {} ({} tied)", rate->passed, rate->plants, rate->tied);
  r.evidence = evidence;
  if (counted > 0 && untestable == counted) {
    r.verdict = "not testable on this plant";
    return r;
  }
  if (rate && rate->plants) {
    const double p = 100.0 * static_cast<double>(rate->passed) / static_cast<double>(rate->plants);
    if (rate->lo >= 0.9 && counted > 0 && pass == counted) r.verdict = fmt::format("reproduced (on {:.0f}% of held-out plants [{:.0f}%, {:.0f}%])", p, 100 * rate->lo, 100 * rate->hi);
    else if (rate->hi <= 0.1 && pass == 0) r.verdict = fmt::format("not reproduced ({:.0f}% of held-out plants [{:.0f}%, {:.0f}%])", p, 100 * rate->lo, 100 * rate->hi);
    else r.verdict = fmt::format("reproduced on {:.0f}% of held-out plants [{:.0f}%, {:.0f}%]; on {} of {} studies", p, 100 * rate->lo, 100 * rate->hi, pass, counted);
    return r;
  }
  if (counted == 0) r.verdict = "not counted: every study was calibrated to show it";
  else if (pass == counted) r.verdict = "reproduced on every study";
  else if (pass == 0 && tie == 0) r.verdict = "not reproduced";
  else if (pass == 0) r.verdict = fmt::format("not shown: inside the noise floor on {} of {} studies, failed on the rest", tie, counted);
  else r.verdict = fmt::format("reproduced on {} of {} studies ({})", pass, counted, passing);
  return r;
}

}  // namespace

std::string VerdictSection(const ReportInputs& in, const std::vector<std::vector<Claim>>& claims,
                           const SweepData* data, const SweepSummary* sweep) {
  std::string md = "## Verdict\n\n";
  md += fmt::format(
      "Each of the paper's claims across the {} studies below and, where the metrics decide it, the {} held-out "
      "plants of section 7 (default study's gains). *Reproduced* needs every counted study and, over the plants, a "
      "95% Wilson interval above 90%; a study the rig was calibrated on to show a claim is listed and not counted; a "
      "comparison inside the seed-only noise floor is a tie, not a win. The evidence column gives each study's "
      "outcome; the measurements are in section 5.\n\n",
      in.studies.size(), sweep ? sweep->plants : 0);
  Table t;
  t.header = {"#", "the paper claims", "verdict", "why (the default study's measurement)", "evidence"};
  for (std::size_t i = 0; i < claims.front().size(); ++i) {
    const Claim& c = claims.front()[i];
    const ClaimRate* rate = nullptr;
    if (sweep)
      for (const ClaimRate& x : sweep->claims)
        if (x.id == c.id) rate = &x;
    const Reading r = Read(in, claims, i, rate);
    t.rows.push_back({c.id, c.text, "**" + r.verdict + "**", c.measured, r.evidence});
  }
  md += MarkdownTable(t);

  if (sweep && data && !sweep->bound.empty()) {
    // Choosing a controller: the bound's failures first (a guarantee), then the typical error.
    struct Row {
      std::string name;
      double rate, upper, median_M;
      std::size_t cycles;
    };
    std::vector<Row> rows;
    for (const BoundRate& b : sweep->bound) {
      double m = 0;
      int n = 0;
      std::size_t cycles = 0;
      for (const SweepCell& cell : sweep->cells)
        if (cell.controller == b.controller) m += cell.max.p50, ++n, cycles += cell.limit_cycles;
      rows.push_back({b.controller, b.plants ? static_cast<double>(b.failing) / static_cast<double>(b.plants) : 1.0,
                      b.upper99, n ? m / n : 0.0, cycles});
    }
    std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
      return a.rate != b.rate ? a.rate < b.rate : a.median_M < b.median_M;
    });
    md += fmt::format("**Choosing a controller.** Over the {} held-out plants, ranked by the share of plants on which "
                      "the paper's bound breaks (then by the median M, averaged over the four sets):", sweep->plants);
    for (std::size_t k = 0; k < rows.size(); ++k)
      md += fmt::format("{} {} breaks it on {:.1f}% (99% bound {:.1f}%), median M {:.2e} rad, {} limit-cycling run{}",
                        k ? ";" : "", data->labels(rows[k].name), 100 * rows[k].rate, 100 * rows[k].upper,
                        rows[k].median_M, rows[k].cycles, rows[k].cycles == 1 ? "" : "s");
    md += fmt::format(". On a rig known only to these ranges, {} has the lowest observed rate (where two 99% bounds "
                      "overlap, the plants cannot tell the two apart); a ranking on the nominal plant alone (section 3) "
                      "is one plant's.\n\n",
                      data->labels(rows.front().name));
  }
  return md;
}

}  // namespace hydroarc::reports

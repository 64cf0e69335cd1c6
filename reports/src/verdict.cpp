#include "verdict.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "hydroarc/reports/tuning_spread.hpp"

namespace hydroarc::reports {

namespace {

// The reading of one claim. The rules, in order:
//   - not testable on every study that counts: "not testable on this plant";
//   - a pass rate over the held-out plants (the claims that metrics decide): reproduced when
//     its Wilson interval lies above 90% and every counted study passes; not reproduced when
//     it lies below 10%, whatever a study shows (the plants say it does not hold on rigs like
//     these; a passing study is named); where every study and plant agree but the plants are
//     too few for the interval to leave 10-90%, the verdict says so; else partly reproduced;
//   - the studies alone: every counted one passes (reproduced), none does, or some (partly).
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
    const std::string plants = fmt::format("{:.0f}% of {} held-out plants [{:.0f}%, {:.0f}%]", p, rate->plants,
                                           100 * rate->lo, 100 * rate->hi);
    const bool every_study = counted > 0 && pass == counted;
    if (rate->hi <= 0.1)
      r.verdict = fmt::format("not reproduced ({}{})", plants,
                              pass ? fmt::format("; passes on {} of {} studies: {}", pass, counted, passing) : "");
    else if (rate->lo >= 0.9 && every_study)
      r.verdict = fmt::format("reproduced (on {})", plants);
    else if (every_study && rate->passed == rate->plants)  // too few plants for an interval above 90%
      r.verdict = fmt::format("reproduced on every study and every plant, but {} plants are too few to bound the rate "
                              "above 90% ({})", rate->plants, plants);
    else if (pass == 0 && rate->passed == 0)  // too few plants for an interval below 10%
      r.verdict = fmt::format("not reproduced on any study or plant, but {} plants are too few to bound the rate below "
                              "10% ({})", rate->plants, plants);
    else
      r.verdict = fmt::format("partly reproduced: on {}; on {} of {} studies", plants, pass, counted);
    return r;
  }
  if (counted == 0) r.verdict = "not counted: every study was calibrated to show it";
  else if (pass == counted) r.verdict = "reproduced on every study";
  else if (pass == 0 && tie == 0) r.verdict = "not reproduced";
  else if (pass == 0) r.verdict = fmt::format("not shown: inside the noise floor on {} of {} studies, failed on the rest", tie, counted);
  else r.verdict = fmt::format("partly reproduced: on {} of {} studies ({})", pass, counted, passing);
  return r;
}

// Choosing a controller: every family over the held-out plants, ranked by the share of plants
// on which the paper's bound breaks (what a guarantee is about), then by the median M; beside
// it, where `make tune-spread` measured it, how far the optimiser's luck moves each family, and
// whether it can undo the order of two neighbours (a tie).
double FailureRate(const BoundRate& b) {
  return b.plants ? static_cast<double>(b.failing) / static_cast<double>(b.plants) : 1.0;
}

// The ranking's order: the share of plants that break the bound, then the median M.
std::vector<const BoundRate*> Ranked(const SweepSummary& sweep) {
  std::vector<const BoundRate*> rows;
  for (const BoundRate& b : sweep.bound) rows.push_back(&b);
  std::stable_sort(rows.begin(), rows.end(), [&](const BoundRate* a, const BoundRate* b) {
    return FailureRate(*a) != FailureRate(*b) ? FailureRate(*a) < FailureRate(*b) : a->max_p50 < b->max_p50;
  });
  return rows;
}

// The drawn parameter with the largest |ρ| with a controller's M, "not significant" below the
// 5% level with every drawn parameter tested at once (Bonferroni).
std::string Driver(const SweepData& data, const SweepSummary& sweep, const std::string& controller) {
  const double significant = SpearmanThreshold(sweep.plants, 0.05, std::max<std::size_t>(data.parameters.size(), 1));
  for (const Sensitivity& x : sweep.sensitivities)  // by |ρ| descending: the first is the largest
    if (x.controller == controller)
      return fmt::format("`{}` ρ = {:+.2f}{}", x.parameter, x.rho, std::abs(x.rho) < significant ? " (not significant)" : "");
  return "-";
}

std::string OverlapFifths(const SweepSummary& sweep, const std::string& controller) {
  for (const FifthsRatio& f : sweep.overlap_fifths)
    if (f.controller == controller && f.plants_per_fifth > 0 && !std::isnan(f.ratio()))
      return fmt::format("{:.2f}× ({} / {})", f.ratio(), SciOrDiverged(f.top_M), SciOrDiverged(f.bottom_M));
  return "-";
}

std::string RankingTable(const SweepData& data, const SweepSummary& sweep, const std::vector<TuningSpread>& spread) {
  const std::vector<const BoundRate*> rows = Ranked(sweep);
  auto rate = FailureRate;
  Table t;
  t.header = {"rank", "controller", fmt::format("plants with M > {:.0e} rad or diverged", kPaperBound_rad),
              "99% Clopper-Pearson bound", "median μ (rad)", "median M (rad)", "95th percentile of M (rad)",
              "limit-cycling runs", "what drives its M (largest Spearman ρ)",
              "median M, top fifth of drawn overlaps against the bottom fifth"};
  const double significant = SpearmanThreshold(sweep.plants, 0.05, std::max<std::size_t>(data.parameters.size(), 1));
  const bool spread_known = !spread.empty();
  std::size_t spread_plants = 0, spread_seeds = 0;
  if (spread_known) {
    spread_plants = spread.front().plants, spread_seeds = spread.front().seeds;
    t.header.push_back("tuning spread: failing plants, median M (rad)");
    t.header.push_back("against the next");
  }
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const BoundRate& b = *rows[k];
    t.rows.push_back({fmt::format("{}", k + 1),
                      data.labels(b.controller) + (IsPaperFamily(b.controller) ? "" : " (not in the paper)"),
                      fmt::format("{} of {} ({:.1f}%)", b.failing, b.plants, 100 * rate(b)),
                      fmt::format("{:.2f}%", 100 * b.upper99), SciOrDiverged(b.mu_p50), SciOrDiverged(b.max_p50), SciOrDiverged(b.max_p95),
                      fmt::format("{} of {}", b.limit_cycles, 4 * b.plants), Driver(data, sweep, b.controller),
                      OverlapFifths(sweep, b.controller)});
    if (!spread_known) continue;
    const std::optional<TuningSpread> mine = SpreadOf(spread, b.controller);
    t.rows.back().push_back(mine ? fmt::format("{}-{}; {:.2e} [{:.2e}, {:.2e}]", mine->failing_min, mine->failing_max,
                                               mine->M_median, mine->M_min, mine->M_max)
                                 : "not measured");
    std::string next;
    if (k + 1 < rows.size()) {
      const std::optional<TuningSpread> theirs = SpreadOf(spread, rows[k + 1]->controller);
      next = !mine || !theirs ? "-" : TuningCanReorder(*mine, *theirs) ? "tie: inside both tuning spreads" : "ahead";
    }
    t.rows.back().push_back(next);
  }
  std::string spread_note =
      " The tuning's own spread (`make tune-spread`) is not measured for these gains, so nothing here says which "
      "neighbours the optimiser's luck alone could reorder (before issue 37, on other gains, it could six of seven: "
      "controllers/README.md).";
  if (spread_known)
    spread_note = fmt::format(
        " The tuning spread (`make tune-spread`, bench/configs/tuning_spread.csv): each family tuned again with {} "
        "optimiser seeds on the same training plants, budget and objective, each judged on the same {} held-out "
        "plants of another seed; its failing plants' range and its median M's median [range]. Where the optimiser's "
        "luck alone can reorder two neighbours (their failing ranges overlap, or their counts agree and their median "
        "M ranges overlap), their order here is a tie.",
        spread_seeds, spread_plants);
  return fmt::format("**Choosing a controller.** Over the {} held-out plants, every family ranked by the share of "
                     "plants on which the paper's bound breaks (a plant fails if any of its four runs diverged or "
                     "exceeds it), then by the median M. With 99% confidence, the share of rigs drawn like these on "
                     "which a family breaks the bound is at most its 99% bound (one-sided Clopper-Pearson); where two "
                     "families' bounds overlap, the plants cannot tell them apart. Medians and the 95th percentile pool the four sets' runs (a diverged run counts as "
                     "infinite). The paper's claims above stay about the paper's four; a ranking on the nominal plant "
                     "alone (section 3) is one plant's. What drives a family's M: the drawn parameter whose Spearman "
                     "ρ with the family's M (the worst set's) is the largest in size, and \"not significant\" below "
                     "|ρ| = {:.2f}, the 5% level with every drawn parameter tested at once; a ranking whose rows share "
                     "one driver measures that parameter as much as the laws. The last column asks the same of the "
                     "spool's dead band directly: the median M (each plant's worst set) of the fifth of plants with the "
                     "largest drawn overlap against the fifth with the smallest (1.00× : the dead band does not move "
                     "the family).{}\n\n",
                     sweep.plants, significant, spread_note) +
         MarkdownTable(t) + "\n";
}

// The same held-out plants under each dead-band regime (issue 37), family by family: its rank,
// failing plants, median M, the overlap's fifths and its driver in each, so that a reader sees
// what the dead-band inverse changes and whether a ranking is the dead band's.
std::string RegimesTable(const ReportInputs& in, const SweepData& first_data, const SweepSummary& first) {
  // The default regime's sweep is the caller's; the others are read here and kept alive in
  // `others` while `regimes` points at them.
  struct Other {
    SweepData data;
    SweepSummary summary;
  };
  std::vector<Other> others;
  others.reserve(in.regimes.size());
  for (std::size_t k = 1; k < in.regimes.size(); ++k) {
    SweepData d = ReadSweep(in.regimes[k].dir);
    SweepSummary s = Summarise(d);
    others.push_back({std::move(d), std::move(s)});
  }
  struct Regime {
    const std::string& label;
    const SweepData& data;
    const SweepSummary& summary;
    std::vector<const BoundRate*> ranked;
  };
  std::vector<Regime> regimes;
  regimes.push_back({in.regimes.front().label, first_data, first, Ranked(first)});
  for (std::size_t k = 1; k < in.regimes.size(); ++k)
    regimes.push_back({in.regimes[k].label, others[k - 1].data, others[k - 1].summary, Ranked(others[k - 1].summary)});
  Table t;
  t.header = {"controller"};
  for (const Regime& r : regimes)
    for (const char* what : {"rank", "failing plants", "median M (rad)", "top / bottom fifth of overlaps", "what drives its M"})
      t.header.push_back(fmt::format("{}: {}", r.label, what));
  for (const BoundRate* b : regimes.front().ranked) {
    std::vector<std::string> row = {first_data.labels(b->controller)};
    for (const Regime& r : regimes) {
      const auto mine = std::find_if(r.ranked.begin(), r.ranked.end(), [&](const BoundRate* x) { return x->controller == b->controller; });
      if (mine == r.ranked.end()) {
        row.insert(row.end(), 5, "-");
        continue;
      }
      row.push_back(fmt::format("{}", mine - r.ranked.begin() + 1));
      row.push_back(fmt::format("{} of {}", (*mine)->failing, (*mine)->plants));
      row.push_back(SciOrDiverged((*mine)->max_p50));
      row.push_back(OverlapFifths(r.summary, b->controller));
      row.push_back(Driver(r.data, r.summary, b->controller));
    }
    t.rows.push_back(std::move(row));
  }
  return fmt::format("**The dead band's part in the ranking.** The same {} held-out plants and the same procedure, "
                     "every family population-tuned in each dead-band regime (`make tune`): {}. The dead-band "
                     "inverse (controllers/dead_band.hpp) applies to every family's command alike; its overlap is "
                     "`[model]`'s, in the default regime the one identified from each plant's own excitation record "
                     "(identification/valve_overlap.hpp), never the plant's truth. A family whose rank or fifths ratio moves between "
                     "the regimes was ranked, in part, by how it sits in the spool's dead band. A rank is the order of the "
                     "ranking above, without its ties: neighbours inside the tuning's spread (measured for the default "
                     "regime only) can trade places by the optimiser's luck, so a rank that moves by one is no change "
                     "by itself.\n\n",
                     first.plants, fmt::join([&] {
                       std::vector<std::string> v;
                       for (const RegimeSweep& r : in.regimes) v.push_back(fmt::format("*{}* (`{}`)", r.label, r.dir.filename().string()));
                       return v;
                     }(), ", ")) +
         MarkdownTable(t) + "\n";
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
    md += RankingTable(*data, *sweep, ReadTuningSpread(in.tuning_spread));
    if (in.regimes.size() > 1) md += "\n" + RegimesTable(in, *data, *sweep);
  }
  return md;
}

}  // namespace hydroarc::reports

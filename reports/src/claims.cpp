#include "hydroarc/reports/claims.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include <fmt/format.h>

namespace hydroarc::reports {

namespace {

constexpr int kSets[] = {1, 2, 3, 4};

double MeanAbsTail(const Columns& tr, double window) {
  const auto& t = tr["t_s"];
  const auto& e = tr["e_rad"];
  const double t_end = t.back();
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t_end - window) sum += std::abs(e[k]), ++n;
  return n ? sum / n : 0.0;
}

// The reference's events before the largest |e|: a *start from standstill* (the reference at
// rest for at least 0.2 s, then moving) or a *reversal* (q̇_d through zero without a rest).
struct MaxEvent {
  double t_max = 0;
  std::string kind;  ///< "start", "reversal" or "" (neither within the window)
  double after_s = 0;
};
MaxEvent MaxErrorEvent(const Columns& tr, double window) {
  const auto& t = tr["t_s"];
  const auto& e = tr["e_rad"];
  const auto& qd = tr["qd_rad"];
  MaxEvent out;
  if (t.size() < 3) return out;
  std::size_t kmax = 0;
  for (std::size_t k = 0; k < e.size(); ++k)
    if (std::abs(e[k]) > std::abs(e[kmax])) kmax = k;
  out.t_max = t[kmax];
  const double T = t[1] - t[0];
  constexpr double kRest_rad_s = 2e-3;
  const auto rest_samples = static_cast<std::size_t>(0.2 / T);
  auto v = [&](std::size_t k) { return k > 0 && k + 1 < qd.size() ? (qd[k + 1] - qd[k - 1]) / (2 * T) : 0.0; };
  // A reversal passes through |q̇_d| < the rest threshold for a few ms: it is told from a
  // start by the rest's length, and by the sign of the motion before and after it.
  std::size_t still = rest_samples;  // the run starts at rest
  double last_moving = 0;
  for (std::size_t k = 1; k <= kmax; ++k) {
    const bool at_rest = std::abs(v(k)) < kRest_rad_s;
    if (!at_rest && still >= rest_samples) out.kind = "start", out.after_s = t[kmax] - t[k];
    else if (!at_rest && last_moving * v(k) < 0) out.kind = "reversal", out.after_s = t[kmax] - t[k];
    if (!at_rest) last_moving = v(k);
    still = at_rest ? still + 1 : 0;
  }
  if (out.after_s > window) out.kind.clear();
  return out;
}

std::string Sci(double v) { return fmt::format("{:.2e}", v); }

// "μ vs PID in Sets 1, 2; M vs DRC in Set 4": comparisons grouped by what was compared, every
// one of them listed (a list cut short would hide what it lists).
std::string Grouped(const std::map<std::string, std::vector<int>>& by) {
  std::string out;
  for (const auto& [what, sets] : by) {
    std::string list;
    for (int set : sets) list += fmt::format("{}{}", list.empty() ? "" : ", ", set);
    out += fmt::format("{}{} in Set{} {}", out.empty() ? "" : "; ", what, sets.size() > 1 ? "s" : "", list);
  }
  return out;
}

Claim Make(std::string id, std::string text, std::string claimed, std::string measured, Outcome o, bool gating) {
  return {std::move(id), std::move(text), std::move(claimed), std::move(measured), o == Outcome::kPass, gating, o};
}

// The outcome of comparisons that should all come out one way: any against it fails, any
// tie (and none against) ties.
Outcome Of(int against, int ties) { return against ? Outcome::kFail : ties ? Outcome::kTie : Outcome::kPass; }

const char* Word(int c) { return c < 0 ? "smaller than" : c > 0 ? "larger than" : "tied with"; }

}  // namespace

const char* OutcomeName(Outcome o) {
  switch (o) {
    case Outcome::kPass: return "pass";
    case Outcome::kFail: return "fail";
    case Outcome::kTie: return "tie";
    case Outcome::kNotTestable: return "not testable";
  }
  return "?";
}

namespace {

// 1: the bound
Claim BoundClaim(const StudyData& s) {
  double worst = 0;
  bool diverged = false, broken = false;
  for (int set : kSets) {
    const MetricsRow& m = s.At(set, "arc");
    worst = std::isnan(m.max) ? m.max : std::max(worst, m.max);
    diverged = diverged || m.status != "ok";
    broken = broken || BreaksBound(m.status == "ok", m.max);
  }
  return Make("1", "ARC's |e| stays below 5e-3 rad in all four sets", "M <= 5.00e-03 rad",
              fmt::format("max over sets M = {}{}", Sci(worst), diverged ? "; a run DIVERGED" : ""),
              broken ? Outcome::kFail : Outcome::kPass, true);
}

// 3: ARC best in μ, M, σ everywhere
Claim ArcBestClaim(const StudyData& s, const NoiseFloor& noise, const std::string& tie_note) {
  const std::vector<std::string> others = {"drc", "ffpid", "pid"};
  int wins = 0, ties = 0, losses = 0;
  std::map<std::string, std::vector<int>> lost, tied;
  for (int set : kSets) {
    const MetricsRow& a = s.At(set, "arc");
    for (const auto& o : others) {
      const MetricsRow& b = s.At(set, o);
      const std::tuple<const char*, Metric, double, double> stats[] = {
          {"μ", Metric::kMu, a.mu, b.mu}, {"M", Metric::kMax, a.max, b.max}, {"σ", Metric::kSigma, a.sigma, b.sigma}};
      for (const auto& [name, m, va, vb] : stats) {
        const int c = noise.Compare(set, "arc", va, o, vb, m);
        const std::string what = fmt::format("{} vs {}", name, s.labels(o));
        if (c < 0) ++wins;
        else if (c == 0) ++ties, tied[what].push_back(set);
        else ++losses, lost[what].push_back(set);
      }
    }
  }
  std::string m = fmt::format("{} wins, {} ties, {} losses of 36", wins, ties, losses);
  if (losses) m += "; loses " + Grouped(lost);
  if (ties) m += "; ties " + Grouped(tied);
  return Make("3", "ARC beats DRC, FF-PID and PID in μ, M and σ in every set", "36 of 36 comparisons won" + tie_note,
              m, Of(losses, ties), false);
}

// 4a: PID worst, worst in Set 4; worst of the paper's four (a law the paper did not run cannot
// make its claim fail, nor a plug-in change it).
Claim PidWorstClaim(const StudyData& s, const NoiseFloor& noise, const std::string& tie_note) {
  int against = 0, ties = 0;
  std::map<std::string, std::vector<int>> not_worst, tied;
  for (int set : kSets)
    for (const auto& c : s.controllers) {
      if (c == "pid" || !IsPaperFamily(c)) continue;
      const int cmp = noise.Compare(set, "pid", s.At(set, "pid").mu, c, s.At(set, c).mu, Metric::kMu);
      if (cmp < 0) ++against, not_worst["below " + s.labels(c)].push_back(set);
      else if (cmp == 0) ++ties, tied["with " + s.labels(c)].push_back(set);
    }
  std::string set4;
  for (int set : {1, 2, 3}) {
    const int cmp = noise.CompareSets("pid", 4, s.At(4, "pid").mu, set, s.At(set, "pid").mu, Metric::kMu);
    if (cmp < 0) ++against;
    if (cmp == 0) ++ties;
    set4 += fmt::format("{}Set 4 {} Set {}", set4.empty() ? "" : ", ", Word(cmp), set);
  }
  std::string m = fmt::format("PID μ = {}, {}, {}, {}; {}", Sci(s.At(1, "pid").mu), Sci(s.At(2, "pid").mu),
                              Sci(s.At(3, "pid").mu), Sci(s.At(4, "pid").mu), set4);
  if (!not_worst.empty()) m += "; not the worst: " + Grouped(not_worst);
  if (!tied.empty()) m += "; tied " + Grouped(tied);
  return Make("4a", "PID is worst in every set, worst of all in Set 4",
              "μ(PID) the largest of the paper's four in each set; largest in Set 4" + tie_note, m, Of(against, ties), false);
}

// 4b: FF-PID improves on PID
Claim FfpidImprovesClaim(const StudyData& s, const NoiseFloor& noise, const std::string& tie_note) {
  int better = 0, ties = 0, worse = 0;
  for (int set : kSets) {
    const int c = noise.Compare(set, "ffpid", s.At(set, "ffpid").mu, "pid", s.At(set, "pid").mu, Metric::kMu);
    better += c < 0, ties += c == 0, worse += c > 0;
  }
  return Make("4b", "FF-PID improves on PID", "μ(FF-PID) < μ(PID) in 4 of 4 sets" + tie_note,
              fmt::format("smaller in {}, tied in {}, larger in {} of 4 sets", better, ties, worse),
              Of(worse, ties), false);
}

// 4c: FF-PID ~ DRC in μ, DRC smaller σ
Claim FfpidLikeDrcClaim(const StudyData& s, const NoiseFloor& noise, const std::string& tie_note) {
  double worst_ratio = 1;
  int smaller = 0, ties = 0, larger = 0;
  for (int set : kSets) {
    const double r = s.At(set, "ffpid").mu / s.At(set, "drc").mu;
    worst_ratio = std::max(worst_ratio, std::max(r, 1 / r));
    const int c = noise.Compare(set, "drc", s.At(set, "drc").sigma, "ffpid", s.At(set, "ffpid").sigma, Metric::kSigma);
    smaller += c < 0, ties += c == 0, larger += c > 0;
  }
  return Make("4c", "FF-PID and DRC have similar μ, DRC the smaller σ",
              "μ within a factor 1.5; σ(DRC) < σ(FF-PID) in 4 of 4 sets" + tie_note,
              fmt::format("largest μ ratio {:.2f}; σ(DRC) smaller in {}, tied in {}, larger in {} of 4", worst_ratio,
                          smaller, ties, larger),
              worst_ratio > 1.5 ? Outcome::kFail : Of(larger, ties), false);
}

}  // namespace

std::vector<Claim> EvaluateMetricClaims(const StudyData& s, const NoiseFloor& noise) {
  const std::string tie_note = noise.empty() ? "" : " (ties: inside the seed-only noise floor)";
  return {BoundClaim(s),
          ArcBestClaim(s, noise, tie_note),
          PidWorstClaim(s, noise, tie_note),
          FfpidImprovesClaim(s, noise, tie_note),
          FfpidLikeDrcClaim(s, noise, tie_note)};
}

std::vector<Claim> EvaluateClaims(const StudyData& s, const ClaimContext& ctx) {
  const std::vector<Claim> from_metrics = EvaluateMetricClaims(s, ctx.noise);
  std::vector<Claim> out = {from_metrics.front()};  // 1, then 2, as the paper numbers them
  {  // 2: back to the noise level
    double worst = 0;
    std::string per_set;
    for (int set : kSets) {
      const double m = MeanAbsTail(s.Trace(set, "arc"), ctx.final_rest_window_s);
      worst = std::max(worst, m);
      per_set += fmt::format("{}{}", per_set.empty() ? "" : ", ", Sci(m));
    }
    out.push_back(Make("2", "after large acceleration and deceleration ARC's error returns to the measurement-noise level",
                       fmt::format("mean |e| at rest after the motion <= one encoder count ({} rad)", Sci(ctx.encoder_resolution_rad)),
                       fmt::format("last {:.1f} s, Sets 1-4: {}", ctx.final_rest_window_s, per_set),
                       worst <= ctx.encoder_resolution_rad ? Outcome::kPass : Outcome::kFail, false));
  }
  out.insert(out.end(), from_metrics.begin() + 1, from_metrics.end());
  {  // 5: DRC biased in A, near zero in B
    const std::string text = "DRC's error is biased (always > 0) in Posture A (Sets 1, 3) and near zero in Posture B (Sets 2, 4)";
    const std::string claimed = "e > 0 in >= 90% of Sets 1, 3; |mean e| of Sets 2, 4 < 1/3 of Posture A's";
    double frac[5] = {}, mean[5] = {};
    for (int set : kSets) {
      const auto& e = s.Trace(set, "drc")["e_rad"];
      frac[set] = static_cast<double>(std::count_if(e.begin(), e.end(), [](double v) { return v > 0; })) / e.size();
      mean[set] = s.At(set, "drc").mean_e;
    }
    const std::string m = fmt::format("e > 0 in {:.0f}%, {:.0f}%, {:.0f}%, {:.0f}% of Sets 1-4; mean e = {}, {}, {}, {}",
                                      100 * frac[1], 100 * frac[2], 100 * frac[3], 100 * frac[4], Sci(mean[1]),
                                      Sci(mean[2]), Sci(mean[3]), Sci(mean[4]));
    const bool biased_a = frac[1] >= 0.9 && frac[3] >= 0.9;
    const bool small_b = std::abs(mean[2]) < std::min(mean[1], mean[3]) / 3 && std::abs(mean[4]) < std::min(mean[1], mean[3]) / 3;
    if (!ctx.no_posture_bias_mechanism.empty())
      out.push_back(Make("5", text, claimed, fmt::format("{} ({})", ctx.no_posture_bias_mechanism, m), Outcome::kNotTestable,
                         false));
    else
      out.push_back(Make("5", text, claimed, m, biased_a && small_b ? Outcome::kPass : Outcome::kFail, false));
  }
  {  // 6: largest ARC error at a start from standstill (a reversal is told apart)
    int starts = 0, reversals = 0;
    std::string per_set;
    for (int set : kSets) {
      const MaxEvent ev = MaxErrorEvent(s.Trace(set, "arc"), ctx.start_window_s);
      starts += ev.kind == "start";
      reversals += ev.kind == "reversal";
      per_set += fmt::format("{}Set {}: {:.2f} s, {}", per_set.empty() ? "" : "; ", set, ev.t_max,
                             ev.kind == "start"      ? fmt::format("{:.2f} s after a start from standstill", ev.after_s)
                             : ev.kind == "reversal" ? fmt::format("{:.2f} s after a reversal", ev.after_s)
                                                     : "after neither");
    }
    out.push_back(Make("6", "the largest ARC errors occur when the cylinder starts from standstill",
                       fmt::format("max |e| within {:.1f} s after the reference leaves a rest of >= 0.2 s, 4 of 4 sets",
                                   ctx.start_window_s),
                       fmt::format("after a start {} of 4, after a reversal {} of 4 ({})", starts, reversals, per_set),
                       starts == 4 ? Outcome::kPass : Outcome::kFail, false));
  }
  out.push_back(EvaluateAdaptationClaim(s, ctx));
  {  // θ̂ inside its bounds
    bool inside = true;
    for (int set : kSets) {
      const Columns& tr = s.Trace(set, "arc");
      for (int i = 0; i < 7; ++i)
        for (double th : tr[fmt::format("theta{}", i + 1)])
          inside = inside && th >= ctx.theta_min[i] && th <= ctx.theta_max[i];
    }
    out.push_back(Make("θ", "the projection keeps θ̂ inside [θ_min, θ_max] (Section 3)", "θ_min <= θ̂ <= θ_max at every sample",
                       inside ? "inside at every sample of Sets 1-4" : "OUTSIDE its bounds",
                       inside ? Outcome::kPass : Outcome::kFail, true));
  }
  return out;
}

// 7: the projection adaptation compensates the posture's change of parameters (paper, Sections
// 4 and 5: "the comparison between DRC and ARC illustrated the effectiveness of the parameter
// adaptation"). Two parts, both needed: θ̂1 (1/J, what the posture changes) learns its
// posture's value, ending within 10% of it or having closed at least half the gap from θ̂1(0),
// and ARC's μ is below DRC's in every set. The references' inertia share and the time each θ̂
// spends on a bound say how much the runs could teach the adaptation, and what it did instead.
Claim EvaluateAdaptationClaim(const StudyData& s, const ClaimContext& ctx) {
  const std::string text = "the projection adaptation compensates the change of the arm's parameters between postures, "
                           "so ARC beats DRC";
  const std::string claimed = "θ̂1 ends each run within 10% of its posture's 1/J or half-way there from θ̂1(0); "
                              "ARC's μ < DRC's in Sets 1-4";
  if (ctx.truth.empty())
    return Make("7", text, claimed, "not testable: the study gave no plant truth for θ", Outcome::kNotTestable, false);
  std::string postures, bounds;
  int learnt = 0, from_near = 0;  // sets whose θ̂1 met the criterion; of them, those that started there
  for (int posture = 0; posture < 2; ++posture) {
    std::string per_theta;
    for (int i = 0; i < 3; ++i) {
      const double truth = ctx.truth.theta[posture][i];
      std::string ends, per_set;
      double start = 0;
      for (int set : kSets) {
        if (s.At(set, "arc").posture != (posture ? "B" : "A")) continue;  // as metrics.csv says
        const auto& th = s.Trace(set, "arc")[fmt::format("theta{}", i + 1)];
        start = th.front();
        const double near = 0.1 * std::abs(truth);
        const double gap0 = std::abs(th.front() - truth), gap = std::abs(th.back() - truth);
        const double fraction = gap0 > 0 ? 1 - gap / gap0 : 1.0;
        ends += fmt::format("{}{:.3g}", ends.empty() ? "" : ", ", th.back());
        if (i != 0) continue;
        // From within 10% the share of the gap closed is a ratio of two small numbers: say
        // whether it stayed there instead.
        per_set += fmt::format("{}Set {} {}", per_set.empty() ? "" : ", ", set,
                               gap0 <= near ? (gap <= near ? "started and stayed within 10%" : "started within 10% and left it")
                                            : fmt::format("closed {:.0f}% of the gap", 100 * fraction));
        const bool met = gap <= near || fraction >= 0.5;
        learnt += met;
        from_near += met && gap0 <= near;
      }
      per_theta += i == 0 ? fmt::format("θ̂1 {:.3g} → {} (plant {:.3g}; {})", start, ends, truth, per_set)
                          : fmt::format(", θ̂{} {:.3g} → {} (plant {:.3g})", i + 1, start, ends, truth);
    }
    std::string sets;
    for (int set : kSets)
      if (s.At(set, "arc").posture == (posture ? "B" : "A")) sets += fmt::format("{}{}", sets.empty() ? "" : ", ", set);
    postures += fmt::format("{}Posture {} (Sets {}): {}", posture ? "; " : "", posture ? 'B' : 'A', sets, per_theta);
  }
  for (int set : kSets) {
    const Columns& tr = s.Trace(set, "arc");
    for (int i : {0, 1, 2, 3, 5, 6}) {
      const auto& th = tr[fmt::format("theta{}", i + 1)];
      const auto on = std::count_if(th.begin(), th.end(), [&](double v) {
        return v <= ctx.theta_min[i] || v >= ctx.theta_max[i];
      });
      const double share = static_cast<double>(on) / static_cast<double>(th.size());
      if (share > ctx.on_bound_fraction)
        bounds += fmt::format("{}θ̂{} Set {} {:.0f}%", bounds.empty() ? "" : ", ", i + 1, set, 100 * share);
    }
  }
  int ties = 0, larger = 0;
  std::string ratios;
  for (int set : kSets) {
    const double a = s.At(set, "arc").mu, d = s.At(set, "drc").mu;
    const int c = ctx.noise.Compare(set, "arc", a, "drc", d, Metric::kMu);
    ties += c == 0, larger += c > 0;
    ratios += fmt::format("{}{:.2f}{}", ratios.empty() ? "" : ", ", a / d, c == 0 ? " (tie)" : "");
  }
  const std::string measured = fmt::format(
      "{}; θ̂1 ended within 10% of its posture's value or half-way there in {} of 4 sets ({} of them started within "
      "10%); inertia is {:.1f}%, {:.1f}%, {:.1f}%, {:.1f}% of the "
      "rigid-body torque's peak along Sets 1-4 (what the references can teach θ̂1); on a bound > {:.0f}% of a run: {}; ARC μ / DRC μ in Sets 1-4: {}",
      postures, learnt, from_near, 100 * ctx.truth.inertia_share[0], 100 * ctx.truth.inertia_share[1],
      100 * ctx.truth.inertia_share[2], 100 * ctx.truth.inertia_share[3], 100 * ctx.on_bound_fraction,
      bounds.empty() ? "none" : bounds, ratios);
  const Outcome o = learnt < 4 || larger > 0 ? Outcome::kFail : ties ? Outcome::kTie : Outcome::kPass;
  return Make("7", text, claimed, measured, o, false);
}

}  // namespace hydroarc::reports

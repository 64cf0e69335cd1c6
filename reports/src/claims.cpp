#include "hydroarc/reports/claims.hpp"

#include <algorithm>
#include <cmath>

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

// True when the instant of the largest |e| lies shortly after the reference leaves rest
// (|q̇_d| small, then growing): a start from standstill or a reversal of the motion.
bool MaxErrorAtAStart(const Columns& tr, double window, double* t_max) {
  const auto& t = tr["t_s"];
  const auto& e = tr["e_rad"];
  const auto& qd = tr["qd_rad"];
  std::size_t kmax = 0;
  for (std::size_t k = 0; k < e.size(); ++k)
    if (std::abs(e[k]) > std::abs(e[kmax])) kmax = k;
  *t_max = t[kmax];
  const double T = t[1] - t[0];
  auto speed = [&](std::size_t k) { return k + 1 < qd.size() && k > 0 ? std::abs(qd[k + 1] - qd[k - 1]) / (2 * T) : 0.0; };
  const std::size_t back = static_cast<std::size_t>(window / T);
  for (std::size_t k = kmax > back ? kmax - back : 1; k <= kmax; ++k)
    if (speed(k) < 2e-3 && speed(std::min(k + 50, qd.size() - 2)) > speed(k)) return true;
  return false;
}

std::string Sci(double v) { return fmt::format("{:.2e}", v); }

}  // namespace

std::vector<Claim> EvaluateMetricClaims(const StudyData& s) {
  std::vector<Claim> out;
  const std::vector<std::string> others = {"drc", "ffpid", "pid"};

  {  // 1: the bound
    double worst = 0;
    bool diverged = false;
    for (int set : kSets) {
      worst = std::max(worst, s.At(set, "arc").max);
      diverged = diverged || s.At(set, "arc").status != "ok";
    }
    out.push_back({"1", "ARC's |e| stays below 5e-3 rad in all four sets", "M < 5.00e-03 rad",
                   fmt::format("max over sets M = {}{}", Sci(worst), diverged ? "; a run DIVERGED" : ""),
                   worst < kPaperBound_rad && !diverged, true});
  }
  {  // 3: ARC best in μ, M, σ everywhere
    int wins = 0, total = 0;
    std::string losses;
    for (int set : kSets) {
      const MetricsRow& a = s.At(set, "arc");
      for (const auto& o : others) {
        const MetricsRow& b = s.At(set, o);
        const std::pair<const char*, std::pair<double, double>> stats[] = {
            {"μ", {a.mu, b.mu}}, {"M", {a.max, b.max}}, {"σ", {a.sigma, b.sigma}}};
        for (const auto& [name, v] : stats) {
          ++total;
          if (v.first < v.second) ++wins;
          else if (losses.size() < 160) losses += fmt::format("{}Set {} {} vs {}", losses.empty() ? "" : "; ", set, name, o);
        }
      }
    }
    out.push_back({"3", "ARC beats DRC, FF-PID and PID in μ, M and σ in every set", "36 of 36 comparisons",
                   fmt::format("{} of {}{}", wins, total, losses.empty() ? "" : " (loses: " + losses + ")"),
                   wins == total, false});
  }
  {  // 4a: PID worst, worst in Set 4
    bool worst_everywhere = true;
    for (int set : kSets)
      for (const auto& c : s.controllers)
        if (c != "pid" && s.At(set, c).mu > s.At(set, "pid").mu) worst_everywhere = false;
    int worst_set = 1;
    for (int set : kSets)
      if (s.At(set, "pid").mu > s.At(worst_set, "pid").mu) worst_set = set;
    out.push_back({"4a", "PID is worst in every set, worst of all in Set 4", "μ(PID) largest in each set; largest in Set 4",
                   fmt::format("PID μ = {}, {}, {}, {}; worst in every set: {}; its worst set: {}", Sci(s.At(1, "pid").mu),
                               Sci(s.At(2, "pid").mu), Sci(s.At(3, "pid").mu), Sci(s.At(4, "pid").mu),
                               worst_everywhere ? "yes" : "no", worst_set),
                   worst_everywhere && worst_set == 4, false});
  }
  {  // 4b: FF-PID improves on PID
    int better = 0;
    for (int set : kSets) better += s.At(set, "ffpid").mu < s.At(set, "pid").mu;
    out.push_back({"4b", "FF-PID improves on PID", "μ(FF-PID) < μ(PID) in 4 of 4 sets",
                   fmt::format("{} of 4 sets", better), better == 4, false});
  }
  {  // 4c: FF-PID ~ DRC in μ, DRC smaller σ
    double worst_ratio = 1;
    int drc_smaller_sigma = 0;
    for (int set : kSets) {
      const double r = s.At(set, "ffpid").mu / s.At(set, "drc").mu;
      worst_ratio = std::max(worst_ratio, std::max(r, 1 / r));
      drc_smaller_sigma += s.At(set, "drc").sigma < s.At(set, "ffpid").sigma;
    }
    out.push_back({"4c", "FF-PID and DRC have similar μ, DRC the smaller σ",
                   "μ within a factor 1.5; σ(DRC) < σ(FF-PID) in 4 of 4 sets",
                   fmt::format("largest μ ratio {:.2f}; σ(DRC) smaller in {} of 4", worst_ratio, drc_smaller_sigma),
                   worst_ratio <= 1.5 && drc_smaller_sigma == 4, false});
  }
  return out;
}

std::vector<Claim> EvaluateClaims(const StudyData& s, const ClaimContext& ctx) {
  const std::vector<Claim> from_metrics = EvaluateMetricClaims(s);
  std::vector<Claim> out = {from_metrics.front()};  // 1, then 2, as the paper numbers them
  {  // 2: back to the noise level
    double worst = 0;
    std::string per_set;
    for (int set : kSets) {
      const double m = MeanAbsTail(s.Trace(set, "arc"), ctx.final_rest_window_s);
      worst = std::max(worst, m);
      per_set += fmt::format("{}{}", per_set.empty() ? "" : ", ", Sci(m));
    }
    out.push_back({"2", "after large acceleration and deceleration ARC's error returns to the measurement-noise level",
                   fmt::format("mean |e| at rest after the motion <= one encoder count ({})", Sci(ctx.encoder_resolution_rad)),
                   fmt::format("last {:.1f} s, Sets 1-4: {}", ctx.final_rest_window_s, per_set),
                   worst <= ctx.encoder_resolution_rad, true});
  }
  out.insert(out.end(), from_metrics.begin() + 1, from_metrics.end());
  {  // 5: DRC biased in A, near zero in B
    double frac[5] = {}, mean[5] = {};
    for (int set : kSets) {
      const auto& e = s.Trace(set, "drc")["e_rad"];
      frac[set] = static_cast<double>(std::count_if(e.begin(), e.end(), [](double v) { return v > 0; })) / e.size();
      mean[set] = s.At(set, "drc").mean_e;
    }
    const bool biased_a = frac[1] >= 0.9 && frac[3] >= 0.9;
    const bool small_b = std::abs(mean[2]) < std::min(mean[1], mean[3]) / 3 && std::abs(mean[4]) < std::min(mean[1], mean[3]) / 3;
    out.push_back({"5", "DRC's error is biased (always > 0) in Posture A (Sets 1, 3) and near zero in Posture B (Sets 2, 4)",
                   "e > 0 in >= 90% of Sets 1, 3; |mean e| of Sets 2, 4 < 1/3 of Posture A's",
                   fmt::format("e > 0 in {:.0f}%, {:.0f}%, {:.0f}%, {:.0f}% of Sets 1-4; mean e = {}, {}, {}, {}",
                               100 * frac[1], 100 * frac[2], 100 * frac[3], 100 * frac[4], Sci(mean[1]), Sci(mean[2]),
                               Sci(mean[3]), Sci(mean[4])),
                   biased_a && small_b, false});
  }
  {  // 6: largest ARC error at a start from standstill
    int at_start = 0;
    std::string times;
    for (int set : kSets) {
      double t = 0;
      at_start += MaxErrorAtAStart(s.Trace(set, "arc"), ctx.start_window_s, &t);
      times += fmt::format("{}{:.2f} s", times.empty() ? "" : ", ", t);
    }
    out.push_back({"6", "the largest ARC errors occur when the cylinder starts from standstill",
                   fmt::format("max |e| within {:.1f} s after the reference leaves rest, 4 of 4 sets", ctx.start_window_s),
                   fmt::format("{} of 4 (max at {})", at_start, times), at_start == 4, false});
  }
  {  // θ̂ inside its bounds
    bool inside = true;
    for (int set : kSets) {
      const Columns& tr = s.Trace(set, "arc");
      for (int i = 0; i < 7; ++i)
        for (double th : tr[fmt::format("theta{}", i + 1)])
          inside = inside && th >= ctx.theta_min[i] && th <= ctx.theta_max[i];
    }
    out.push_back({"θ", "the projection keeps θ̂ inside [θ_min, θ_max] (Section 3)", "θ_min <= θ̂ <= θ_max at every sample",
                   inside ? "inside at every sample of Sets 1-4" : "OUTSIDE its bounds", inside, true});
  }
  return out;
}

}  // namespace hydroarc::reports

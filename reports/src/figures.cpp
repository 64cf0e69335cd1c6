#include "hydroarc/reports/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroarc::reports {

namespace {

const char* kColors[] = {"#d62728", "#1f77b4", "#2ca02c", "#ff7f0e"};  // ARC's traces, and one per set
std::string Header(const std::string& name, int width, int height) {
  // One script, two terminals: the body is replayed for the SVG.
  return fmt::format(
      "set datafile separator ','\nset key autotitle columnhead\nset grid lc rgb '#dddddd'\n"
      "set terminal pngcairo size {},{} font 'DejaVu Sans,11' noenhanced\nset output '{}.png'\n",
      width, height, name);
}

}  // namespace

void Plot(const std::filesystem::path& dir, const std::string& name, const std::string& csv_text,
          const std::string& script_body) {
  std::filesystem::create_directories(dir);
  WriteTextAtomically(dir / (name + ".csv"), csv_text);
  const std::string script = Header(name, 1100, 700) + script_body +
                             fmt::format("\nset terminal svg size 1100,700 font 'DejaVu Sans,11' noenhanced\n"
                                         "set output '{}.svg'\nreplot\nunset output\n", name);
  // A multiplot cannot be replayed with replot: such scripts state both outputs themselves.
  const bool multiplot = script_body.find("multiplot") != std::string::npos;
  WriteTextAtomically(dir / (name + ".gp"), multiplot ? Header(name, 1100, 800) + script_body +
                                                  fmt::format("\nset terminal svg size 1100,800 font 'DejaVu Sans,11' noenhanced\n"
                                                              "set output '{}.svg'\n", name) + script_body + "\nunset output\n"
                                            : script);
  const std::string cmd = fmt::format("cd '{}' && gnuplot '{}.gp' 2> '{}.log'", dir.string(), name, name);
  if (std::system(cmd.c_str()) != 0) {
    std::ifstream log(dir / (name + ".log"));
    std::string first;
    std::getline(log, first);
    throw std::runtime_error(fmt::format("gnuplot failed on {}.gp (is gnuplot-nox installed?): {}",
                                         (dir / name).string(), first));
  }
  std::filesystem::remove(dir / (name + ".log"));
}

namespace {
// Inside gnuplot's '...' a single quote is written twice.
std::string GnuplotQuoted(std::string text) {
  for (std::size_t p = 0; (p = text.find('\'', p)) != std::string::npos; p += 2) text.insert(p, 1, '\'');
  return text;
}

// Figures 8-10: grouped bars of μ, M, σ.
void DrawMetricBars(const StudyData& s, const std::filesystem::path& dir, const std::string& prefix,
                    const std::string& title, std::vector<std::string>& names) {
  const std::pair<const char*, const char*> stats[] = {{"mu", "mean |e|  mu (rad)"}, {"max", "max |e|  M (rad)"},
                                                       {"sigma", "sigma of e, as printed (rad)"}};
  for (const auto& [stat, ylabel] : stats) {
    std::string csv = "set";
    for (const auto& c : s.controllers) csv += fmt::format(",{}", s.labels(c));
    csv += "\n";
    for (int set = 1; set <= 4; ++set) {
      csv += fmt::format("Set {}", set);
      for (const auto& c : s.controllers) {
        const MetricsRow& m = s.At(set, c);
        csv += fmt::format(",{:.6e}", std::string(stat) == "mu" ? m.mu : std::string(stat) == "max" ? m.max : m.sigma);
      }
      csv += "\n";
    }
    std::string plot = fmt::format(
        "set style data histogram\nset style histogram clustered gap 1\nset style fill solid 0.85 border -1\n"
        "set boxwidth 0.9\nset logscale y\nset format y '%.0e'\nset ylabel '{}'\nset key top left\n"
        "set title '{}: {} per set and controller (log scale)'\nplot ",
        ylabel, GnuplotQuoted(title), stat);
    for (std::size_t i = 0; i < s.controllers.size(); ++i)
      plot += fmt::format("{}'{}_{}.csv' using {}:xtic(1) lc rgb '{}'", i ? ", " : "", prefix, stat, i + 2, ControllerColour(i));
    Plot(dir, fmt::format("{}_{}", prefix, stat), csv, plot);
    names.push_back(fmt::format("{}_{}", prefix, stat));
  }
}

// Figures 4-7: reference above, every controller's error below on the same axes.
void DrawErrorFigures(const StudyData& s, const std::filesystem::path& dir, const std::string& prefix,
                      std::vector<std::string>& names) {
  for (int set = 1; set <= 4; ++set) {
    std::string csv = "t_s,qd_rad";
    for (const auto& c : s.controllers) csv += fmt::format(",{}", s.labels(c));
    csv += "\n";
    const Columns& ref = s.Trace(set, s.controllers.front());
    for (std::size_t k = 0; k < ref.rows(); k += 5) {
      csv += fmt::format("{:.3f},{:.6g}", ref["t_s"][k], ref["qd_rad"][k]);
      for (const auto& c : s.controllers) {
        const auto& e = s.Trace(set, c)["e_rad"];
        csv += k < e.size() ? fmt::format(",{:.6g}", e[k]) : ",NaN";
      }
      csv += "\n";
    }
    const std::string name = fmt::format("{}_error_set{}", prefix, set);
    std::string plot = fmt::format(
        "set multiplot layout 2,1 title '{}: tracking error e = q - q_d of every controller'\n"
        "set ylabel 'q_d (rad)'\nunset xlabel\nset key off\nplot '{}.csv' using 1:2 with lines lw 2 lc rgb 'black'\n"
        "set ylabel 'e (rad)'\nset xlabel 't (s)'\nset key outside top center horizontal\nset format y '%.1e'\nplot ",
        SetTitle(s, set), name);
    // ARC drawn last and thicker, so that the others do not cover it.
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < s.controllers.size(); ++i)
      if (s.controllers[i] != "arc") order.push_back(i);
    for (std::size_t i = 0; i < s.controllers.size(); ++i)
      if (s.controllers[i] == "arc") order.push_back(i);
    for (std::size_t j = 0; j < order.size(); ++j) {
      const std::size_t i = order[j];
      plot += fmt::format("{}'{}.csv' using 1:{} with lines lw {} lc rgb '{}'", j ? ", " : "", name, i + 3,
                          s.controllers[i] == "arc" ? 2.0 : 1.0, ControllerColour(i));
    }
    plot += "\nunset multiplot\nunset format\n";
    Plot(dir, name, csv, plot);
    names.push_back(name);
  }
}

// Figure 13: ARC's error per set, zoomed, with the encoder's +-1 count.
void DrawArcError(const StudyData& s, const std::filesystem::path& dir, const std::string& prefix,
                  double enc, std::vector<std::string>& names) {
  std::string csv = "t_s,Set 1,Set 2,Set 3,Set 4\n";
  std::size_t n = 0;
  for (int set = 1; set <= 4; ++set) n = std::max(n, s.Trace(set, "arc").rows());
  for (std::size_t k = 0; k < n; k += 2) {
    csv += fmt::format("{:.3f}", 1e-3 * static_cast<double>(k));
    for (int set = 1; set <= 4; ++set) {
      const auto& e = s.Trace(set, "arc")["e_rad"];
      csv += k < e.size() ? fmt::format(",{:.6g}", e[k]) : ",NaN";
    }
    csv += "\n";
  }
  const std::string name = prefix + "_arc_error";
  std::string plot = "set multiplot layout 2,2 title 'ARC tracking error per set (dashed: +-1 encoder count)'\n"
                     "set format y '%.1e'\nset xlabel 't (s)'\nset ylabel 'e (rad)'\nset key off\n"
                     "set offsets 0, 0, graph 0.05, graph 0.05\n";  // no trace on the frame
  for (int set = 1; set <= 4; ++set)
    plot += fmt::format("set title '{}'\nset xrange [0:{:.3f}]\nplot '{}.csv' using 1:{} with lines lc rgb '{}', "
                        "{:.6g} dt 2 lc rgb 'gray', -{:.6g} dt 2 lc rgb 'gray'\n",
                        SetTitle(s, set), s.Trace(set, "arc")["t_s"].back(), name, set + 1, kColors[0], enc, enc);
  plot += "set autoscale x\n";
  plot += "unset multiplot\n";
  Plot(dir, name, csv, plot);
  names.push_back(name);
}

// Figures 11-12: feedforward and feedback parts, ARC (Q_Lda, Q_Lds) and FF-PID (Kf q̇_d, PID).
void DrawFeedforwardFeedback(const StudyData& s, const std::filesystem::path& dir, const std::string& prefix,
                             std::vector<std::string>& names) {
  for (int set : {2, 4}) {
    const Columns& a = s.Trace(set, "arc");
    const Columns& f = s.Trace(set, "ffpid");
    std::string csv = "t_s,ARC Q_Lda,ARC Q_Lds,FF-PID Kf qd_dot,FF-PID PID part\n";
    for (std::size_t k = 0; k < std::min(a.rows(), f.rows()); k += 5)
      csv += fmt::format("{:.3f},{:.6g},{:.6g},{:.6g},{:.6g}\n", a["t_s"][k], a["ff_m2_s"][k], a["fb_m2_s"][k],
                         f["ff_m2_s"][k], f["fb_m2_s"][k]);
    const std::string name = fmt::format("{}_ff_fb_{}", prefix, set == 2 ? "p2p" : "sine");
    const std::string plot = fmt::format(
        "set multiplot layout 2,1 title '{}: feedforward and feedback parts of the flow command Q_L (m^2/s)'\n"
        "set format y '%.1e'\nset ylabel 'ARC (m^2/s)'\nset key top right\n"
        "plot '{}.csv' using 1:2 with lines lw 1.5 lc rgb '#d62728', '' using 1:3 with lines lc rgb '#9467bd'\n"
        "set ylabel 'FF-PID (m^2/s)'\nset xlabel 't (s)'\n"
        "plot '{}.csv' using 1:4 with lines lw 1.5 lc rgb '#ff7f0e', '' using 1:5 with lines lc rgb '#8c564b'\n"
        "unset multiplot\n",
        SetTitle(s, set), name, name);
    Plot(dir, name, csv, plot);
    names.push_back(name);
  }
}

// θ̂ of ARC, absolute, on axes a little past the projection's bounds (a θ̂ on its bound is
// then seen to sit there, not clipped by the frame), with the plant's rigid-equivalent θ1..θ3
// per posture where given. θ5 is not adapted (Γ5 = 0).
void DrawTheta(const StudyData& s, const std::filesystem::path& dir, const std::string& prefix,
               const FigureContext& fc, std::vector<std::string>& names) {
  constexpr int kShown[] = {1, 2, 3, 4, 6, 7};
  std::string csv = "t_s";
  for (int set = 1; set <= 4; ++set)
    for (int i : kShown) csv += fmt::format(",s{}_th{}", set, i);
  csv += "\n";
  std::size_t n = 0;
  for (int set = 1; set <= 4; ++set) n = std::max(n, s.Trace(set, "arc").rows());
  for (std::size_t k = 0; k < n; k += 10) {
    csv += fmt::format("{:.3f}", 1e-3 * static_cast<double>(k));
    for (int set = 1; set <= 4; ++set) {
      const Columns& tr = s.Trace(set, "arc");
      for (int i : kShown) {
        const auto& th = tr[fmt::format("theta{}", i)];
        csv += k < th.size() ? fmt::format(",{:.8g}", th[k]) : ",NaN";
      }
    }
    csv += "\n";
  }
  const std::string name = prefix + "_theta";
  // Each posture's plant line in the colour of its first set (from metrics.csv's posture column).
  const char* posture_colour[2] = {"black", "black"};
  for (int set = 4; set >= 1; --set) posture_colour[s.At(set, "arc").posture == "B"] = kColors[set - 1];
  std::string plot = "set multiplot layout 2,3 title 'ARC parameter estimates (lines: Sets 1-4; dashed: bounds; "
                     "dotted: the plant per posture, coloured as its first set)'\nset xlabel 't (s)'\n";
  const char* ylabels[] = {"θ1 = 1/J (1/(kg m^2))", "θ2 = D_f/J (1/s)", "θ3 = f/J (rad/s^2)", "θ4 (rad/s^2)",
                           "θ6 (Pa m^3/s)", "θ7 (Pa m^3/s)"};
  for (int j = 0; j < 6; ++j) {
    const int i = kShown[j] - 1;
    const double lo = fc.theta_min[i], hi = fc.theta_max[i], margin = 0.06 * (hi - lo);
    // One key, in θ4's panel, whose estimate stays near 0 far from its bounds: in the others a
    // key covers the estimates or the plant's lines.
    const bool key_here = kShown[j] == 4;
    plot += fmt::format("set ylabel '{}'\n{}", ylabels[j], key_here ? "set key top right font ',8'\n" : "set key off\n");
    if (hi > lo) plot += fmt::format("set yrange [{:.6g}:{:.6g}]\n", lo - margin, hi + margin);
    plot += "plot ";
    for (int set = 1; set <= 4; ++set)
      plot += fmt::format("{}'{}.csv' using 1:{} with lines lc rgb '{}' title 'Set {}'", set > 1 ? ", " : "", name,
                          1 + (set - 1) * 6 + j + 1, kColors[set - 1], set);
    if (hi > lo)
      plot += fmt::format(", {:.8g} dt 2 lc rgb 'gray' notitle, {:.8g} dt 2 lc rgb 'gray' notitle", lo, hi);
    if (i < 3 && !fc.truth.empty())
      plot += fmt::format(", {:.8g} dt 3 lw 2 lc rgb '{}' notitle, {:.8g} dt 3 lw 2 lc rgb '{}' notitle",
                          fc.truth.theta[0][i], posture_colour[0], fc.truth.theta[1][i], posture_colour[1]);
    if (key_here && !fc.truth.empty())  // the plant's lines, named in the one key
      plot += fmt::format(", NaN dt 3 lw 2 lc rgb '{}' title 'plant, A', NaN dt 3 lw 2 lc rgb '{}' "
                          "title 'plant, B'", posture_colour[0], posture_colour[1]);
    plot += "\nset autoscale y\n";
  }
  plot += "unset multiplot\n";
  Plot(dir, name, csv, plot);
  names.push_back(name);
}

// The hydraulics behind the errors, per posture on the P2P move: p1, p2, ps, the valve
// command and the spool, ARC beside PID (chatter and saturation are judged here).
void DrawHydraulics(const StudyData& s, const std::filesystem::path& dir, const std::string& prefix,
                    std::vector<std::string>& names) {
  for (int set : {1, 2}) {
    const Columns& a = s.Trace(set, "arc");
    const Columns& b = s.Trace(set, "pid");
    const auto pid_at = std::find(s.controllers.begin(), s.controllers.end(), "pid") - s.controllers.begin();
    const char* pid_colour = ControllerColour(static_cast<std::size_t>(pid_at));
    std::string csv = "t_s,ARC p1,ARC p2,ARC ps,ARC u,ARC xv,PID p1,PID p2,PID ps,PID u,PID xv\n";
    for (std::size_t k = 0; k < std::min(a.rows(), b.rows()); k += 2) {
      csv += fmt::format("{:.3f}", a["t_s"][k]);
      for (const Columns* tr : {&a, &b})
        csv += fmt::format(",{:.5g},{:.5g},{:.5g},{:.5g},{:.5g}", 1e-6 * (*tr)["p1_Pa"][k], 1e-6 * (*tr)["p2_Pa"][k],
                           1e-6 * (*tr)["ps_Pa"][k], (*tr)["u_V"][k], (*tr)["xv"][k]);
      csv += "\n";
    }
    const std::string name = fmt::format("{}_hydraulics_{}", prefix, set == 1 ? 'a' : 'b');
    std::string plot = fmt::format("set multiplot layout 3,2 title '{}: hydraulics of ARC (left) and PID (right)'\n"
                                   "set key top right font ',8'\n", SetTitle(s, set));
    const std::pair<const char*, int> rows[] = {{"pressure (MPa)", 2}, {"valve command u (V)", 5}, {"spool x_v (-)", 6}};
    for (const auto& [ylabel, column] : rows)
      for (int side = 0; side < 2; ++side) {
        const int c = column + 5 * side;
        // Headroom above the traces for the key (ps sits at its set point, the pressures' top).
        plot += fmt::format("set ylabel '{}'\n{}set offsets 0, 0, graph {}, graph 0.05\nplot ", ylabel,
                            column == 6 ? "set xlabel 't (s)'\n" : "unset xlabel\n", column == 2 ? 0.4 : 0.1);
        if (column == 2)
          plot += fmt::format("'{0}.csv' using 1:{1} with lines lc rgb '#d62728', '' using 1:{2} with lines lc rgb "
                              "'#1f77b4', '' using 1:{3} with lines lc rgb 'black'\n", name, c, c + 1, c + 2);
        else
          plot += fmt::format("'{}.csv' using 1:{} with lines lc rgb '{}'\n", name, c, side ? pid_colour : kColors[0]);
      }
    plot += "unset multiplot\n";
    Plot(dir, name, csv, plot);
    names.push_back(name);
  }
}

}  // namespace

std::vector<std::string> DrawStudyFigures(const StudyData& s, const std::filesystem::path& dir,
                                          const std::string& prefix, const std::string& title, bool all,
                                          const FigureContext& fc) {
  std::vector<std::string> names;
  DrawMetricBars(s, dir, prefix, title, names);
  if (!all) return names;
  DrawErrorFigures(s, dir, prefix, names);
  DrawArcError(s, dir, prefix, fc.encoder_resolution_rad, names);
  DrawFeedforwardFeedback(s, dir, prefix, names);
  DrawTheta(s, dir, prefix, fc, names);
  DrawHydraulics(s, dir, prefix, names);
  return names;
}

}  // namespace hydroarc::reports

#include "hydroarc/bench/outputs.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "hydroarc/bench/files.hpp"

namespace hydroarc {

void WriteTraceCsv(const std::filesystem::path& path, const RunResult& run) {
  WriteFileAtomically(path, [&](std::ostream& os) {
    os << "t_s,qd_rad,q_rad,q_meas_rad,e_rad,e_true_rad,u_V,p1_Pa,p2_Pa,ps_Pa,xv,q_link_rad,ff_m2_s,fb_m2_s,"
          "theta1,theta2,theta3,theta4,theta5,theta6,theta7\n";
    for (const TraceRow& r : run.trace) {
      fmt::print(os, "{:.4f},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{:.7g},{:.7g},{:.7g},{:.6g},{:.9g},{:.6g},{:.6g}", r.t,
                 r.qd, r.q, r.q_meas, r.e, r.e_true, r.u_V, r.p1, r.p2, r.ps, r.xv, r.q_link, r.feedforward, r.feedback);
      for (double th : r.theta) fmt::print(os, ",{:.8g}", th);
      os << '\n';
    }
  });
}

void WriteMetricsCsv(const std::filesystem::path& path, const std::vector<RunResult>& runs) {
  WriteFileAtomically(path, [&](std::ostream& os) {
    os << "set,trajectory,posture,controller,mu_rad,max_rad,sigma_rad,rms_rad,mean_e_rad,status,diverged_at_s,reason\n";
    for (const RunResult& r : runs) {
      const ExperimentSet& set = SetById(r.set);
      fmt::print(os, "{},{},{},{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{},{},\"{}\"\n", r.set, set.trajectory,
                 PostureName(set.posture), r.controller, r.metrics.mu_rad, r.metrics.max_rad, r.metrics.sigma_rad,
                 r.metrics.rms_rad, r.metrics.mean_e_rad, r.divergence.diverged ? "diverged" : "ok",
                 r.divergence.diverged ? fmt::format("{:.3f}", r.divergence.time_s) : "", r.divergence.reason);
    }
  });
}

void WriteStudyCsv(const std::filesystem::path& dir, const std::vector<RunResult>& runs) {
  for (const auto& r : runs) WriteTraceCsv(dir / fmt::format("trace_set{}_{}.csv", r.set, r.controller), r);
  WriteMetricsCsv(dir / "metrics.csv", runs);
}

void WriteOpenLoopCsv(const std::filesystem::path& path, const OpenLoopResult& r, double ps_Pa) {
  WriteFileAtomically(path, [&](std::ostream& os) {
    os << "t_s,u_V,q_rad,qdot_rad_s,p1_Pa,p2_Pa,ps_Pa,xv,q_meas_rad,p1_meas_Pa,p2_meas_Pa,ps_meas_Pa\n";
    for (const OpenLoopRow& row : r.rows)
      fmt::print(os, "{:.4f},{:.6g},{:.9g},{:.7g},{:.7g},{:.7g},{:.7g},{:.6g},{:.9g},{:.7g},{:.7g},{:.7g}\n", row.t,
                 row.u_V, row.x[kQ], row.x[kQdot], row.x[kP1], row.x[kP2], ps_Pa, row.x[kXv], row.y.q_rad, row.y.p1_Pa,
                 row.y.p2_Pa, row.y.ps_Pa);
  });
}

}  // namespace hydroarc

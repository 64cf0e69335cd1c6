#pragma once
// The CSV files a run or a study writes (the inputs of reports/).

#include <filesystem>
#include <vector>

#include "hydroarc/bench/runner.hpp"

namespace hydroarc {

/// t_s,qd_rad,q_rad,q_meas_rad,e_rad,e_true_rad,u_V,p1_Pa,p2_Pa,xv,ff_m2_s,fb_m2_s,theta1..theta7
void WriteTraceCsv(const std::filesystem::path& path, const RunResult& run);

/// set,trajectory,posture,controller,mu_rad,max_rad,sigma_rad,rms_rad (+ status columns)
void WriteMetricsCsv(const std::filesystem::path& path, const std::vector<RunResult>& runs);

/// name,label,description of each named controller, from the registry: the report's labels.
std::string ControllersCsv(const std::vector<std::string>& names);

/// A study's files: one trace per run that kept one (trace_setN_NAME.csv, written on
/// `threads` workers, 0: all cores), metrics.csv and controllers.csv, in `dir`.
void WriteStudyCsv(const std::filesystem::path& dir, const std::vector<RunResult>& runs, unsigned threads = 0);

/// t_s,u_V,q_rad,qdot_rad_s,p1_Pa,p2_Pa,ps_Pa,xv and the measured q_meas_rad,p1_meas_Pa,...
void WriteOpenLoopCsv(const std::filesystem::path& path, const OpenLoopResult& r, double ps_Pa);

}  // namespace hydroarc

#pragma once
// The report's verdict: each claim across every study and the held-out plants, in one row,
// and what an engineer choosing a controller can take from the plants. Private to reports.

#include <string>
#include <vector>

#include "hydroarc/reports/report.hpp"
#include "hydroarc/reports/sweep.hpp"

namespace hydroarc::reports {

/// `claims[k]` are study k's; `sweep` may be null (no sweep: the studies alone decide).
std::string VerdictSection(const ReportInputs& in, const std::vector<std::vector<Claim>>& claims,
                           const SweepData* sweep_data, const SweepSummary* sweep);

}  // namespace hydroarc::reports

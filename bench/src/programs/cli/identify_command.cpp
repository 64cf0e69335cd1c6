// hydroarc identify: J, D_f and f from an excitation run (or a given record), by filtered OLS,
// the paper's three columns or Ceres; θ̂(0) as an overlay.
#include <iostream>
#include <optional>

#include <fmt/format.h>

#include "cli/command.hpp"
#include "cli/options.hpp"
#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/files.hpp"
#include "hydroarc/bench/core/identify.hpp"

namespace hydroarc::cli {
namespace {

class IdentifyCommand : public Command {
 public:
  CLI::App* Declare(CLI::App& app) override {
    CLI::App* sub =
        app.add_subcommand("identify", "identification of J, D_f, f: excitation (or a record), OLS and Ceres");
    sub->add_option("--method", method_,
                    "which fit seeds θ̂(0): ols (filtered OLS with pre-sliding, a constant load and a spring, the default), "
                    "paper (the paper's three columns) or ceres")
        ->check(CLI::IsMember({"ols", "paper", "ceres"}));
    sub->add_option("--input", record_in_, "fit this record (t_s,u_V,q_meas_rad,p1_meas_Pa,p2_meas_Pa) instead")
        ->check(CLI::ExistingFile);
    sub->add_option("--record-out", record_out_, "write the excitation record here");
    sub->add_option("--out", identified_out_, "write θ̂(0) as a TOML overlay for --identified");
    AddConfigOption(sub, config_paths_, "TOML config");
    AddPluginOption(sub, plugins);
    return sub;
  }
  std::vector<std::string> OutputFiles() const override { return {record_out_, identified_out_}; }

  int Run(int, char**) override {
    const StudyConfig cfg = LoadStudyConfig(config_paths_);
    std::optional<IdentificationRecord> record;
    if (!record_in_.empty()) record = ReadRecordCsv(record_in_);
    if (!record_out_.empty()) {
      record = RunExcitation(cfg.plant, cfg.identification, Posture::B);
      WriteRecordCsv(record_out_, *record);
    }
    const IdentificationSummary id = Identify(cfg, record, method_);
    std::cout << IdentificationTable(id);
    if (!identified_out_.empty()) {
      WriteFileAtomically(identified_out_, [&](std::ostream& os) { os << IdentifiedToml(id); });
      fmt::print("wrote {}\n", identified_out_);
    }
    return 0;
  }

 private:
  std::string method_ = "ols", record_in_, record_out_, identified_out_;
  std::vector<std::string> config_paths_;
};

}  // namespace

std::unique_ptr<Command> MakeIdentifyCommand() { return std::make_unique<IdentifyCommand>(); }

}  // namespace hydroarc::cli

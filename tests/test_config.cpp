// Configuration: every error names the file, the key and the reason; nothing half-applied.
#include <gtest/gtest.h>

#include "hydroarc/bench/config_io.hpp"
#include "hydroarc/bench/study_config.hpp"

namespace hydroarc {
namespace {

std::string ErrorOf(const std::string& toml_text) {
  try {
    StudyConfig c;
    ApplyToml(toml::parse(toml_text), "my.toml", c);
    CheckStudyConfig(c, "my.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return {};
}

TEST(Config, DefaultsAreValid) { EXPECT_NO_THROW(LoadStudyConfig("")); }

TEST(Config, PartialOverrideKeepsTheRest) {
  StudyConfig c;
  ApplyToml(toml::parse("[plant.cylinder]\nbore_m = 0.05\n"), "my.toml", c);
  EXPECT_EQ(c.plant.cylinder.bore_m, 0.05);
  EXPECT_EQ(c.plant.cylinder.rod_m, 0.022);
}

TEST(Config, IntegersAreAcceptedForRealFields) {
  StudyConfig c;
  ApplyToml(toml::parse("[plant.lines]\nlength_a_m = 2\n"), "my.toml", c);
  EXPECT_EQ(c.plant.lines.length_a_m, 2.0);
}

TEST(Config, RejectsWithFileKeyAndReason) {
  EXPECT_EQ(ErrorOf("[plant.cylinder]\nbore = 1.0\n"), "my.toml: key 'plant.cylinder.bore': unknown key");
  EXPECT_EQ(ErrorOf("[plant.cylinder]\nbore_m = \"wide\"\n"), "my.toml: key 'plant.cylinder.bore_m': expected a number");
  EXPECT_EQ(ErrorOf("[plantx]\n"), "my.toml: key 'plantx': unknown key");
  EXPECT_EQ(ErrorOf("plant = 3\n"), "my.toml: key 'plant': expected a table");
  EXPECT_NE(ErrorOf("[plant.cylinder]\nbore_m = -0.04\n").find("my.toml: key 'plant.cylinder.bore_m': -0.04 m is outside"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[plant.cylinder]\nbore_m = nan\n").find("key 'plant.cylinder.bore_m': value is not a finite number"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[plant.cylinder]\nrod_m = 0.045\n").find("key 'plant.cylinder.rod_m': rod (0.045 m) must be narrower"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[plant.lines]\nlength_a_m = 0\n").find("key 'plant.lines.length_a_m': the head-side dead volume must be > 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[plant.sampling]\nsubsteps = 2.5\n").find("expected an integer"), std::string::npos);
  EXPECT_NE(ErrorOf("[controllers.arc]\ngamma = [1, 2]\n").find("expected an array of 7 numbers"), std::string::npos);
  EXPECT_NE(ErrorOf("[controllers.arc]\ntheta0 = [9, 68.75, 11.25, 0, 1.5e9, 0, 0]\n").find("key 'controllers.arc.theta0[0]'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[trajectories.p2p]\njerk_time_s = 3\n").find("key 'trajectories.p2p.jerk_time_s'"), std::string::npos);
}

TEST(Config, AFailedLoadLeavesTheTargetUntouched) {
  StudyConfig c;
  EXPECT_THROW(ApplyToml(toml::parse("[plant.cylinder]\nbore_m = 0.05\nbogus = 1\n"), "my.toml", c), ConfigError);
  EXPECT_EQ(c.plant.cylinder.bore_m, 0.04);
}

TEST(Config, ValuesOnlyTomlReadsBackAndIgnoresTheDocumentation) {
  StudyConfig c;
  c.plant.valve.gain_AT = 1.07;
  const std::string bare = ToToml(c, false);
  EXPECT_EQ(bare.find('#'), std::string::npos);
  StudyConfig d;
  ApplyToml(toml::parse(bare), "bare.toml", d);
  EXPECT_EQ(ToToml(d), ToToml(c));
}

TEST(Config, PrintedConfigReadsBackToTheSameValues) {
  StudyConfig c;
  c.plant.valve.gain_AT = 1.07;
  c.controllers.Get<ArcParams>("arc").gamma[3] = 1.5e-6;
  const std::string text = ToToml(c);
  StudyConfig d;
  ApplyToml(toml::parse(text), "printed.toml", d);
  EXPECT_EQ(ToToml(d), text);
  EXPECT_EQ(d.plant.valve.gain_AT, 1.07);
  EXPECT_EQ(d.controllers.Get<ArcParams>("arc").gamma[3], 1.5e-6);
}

TEST(ModelTable, DefaultsToTheNominalPlantButTheControllersBulkModulus) {
  const StudyConfig c;
  ModelParams expected = ModelOf(c.plant);
  expected.bulk_modulus_Pa = 1.5e9;  // the paper's βe; the plant's effective 1.4 GPa is truth
  EXPECT_EQ(ToToml(c.model, false), ToToml(expected, false));
}

TEST(ModelTable, InconsistentModelIsRejectedWithItsKey) {
  EXPECT_NE(ErrorOf("[model]\nrod_m = 0.05\n").find("my.toml: key 'model.rod_m': the rod must be narrower"),
            std::string::npos)
      << ErrorOf("[model]\nrod_m = 0.05\n");
}

}  // namespace
}  // namespace hydroarc

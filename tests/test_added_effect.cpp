// A plant effect added through plant/added_effect.hpp, as plant/README.md's recipe says: a toy
// gas strut (a spring about a neutral angle and a damper on the joint), its parameters and its
// torque in this file and one RegisterAddedEffect call. Nothing else of the tree knows it, yet
// the config reads, checks and prints its table, the profiles switch it, the report's effect
// list has it, and the joint feels it in its balance, its rest state and its step control.
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <fmt/format.h>
#include <toml++/toml.h>

#include "config_error_of.hpp"
#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/plugins.hpp"
#include "hydroarc/bench/core/runner.hpp"
#include "hydroarc/bench/core/study_config.hpp"
#include "hydroarc/bench/population/sweep_ranges.hpp"
#include "hydroarc/bench/reproduce/reproduce.hpp"
#include "hydroarc/controllers/registry.hpp"
#include "hydroarc/reports/report.hpp"
#include "hydroarc/plant/added_effect.hpp"
#include "hydroarc/plant/effects.hpp"
#include "hydroarc/plant/hydraulic_joint.hpp"

namespace hydroarc {
namespace {

// ---- The effect: what a user writes ---------------------------------------------------------

struct ToyStrutParams {
  bool enabled = false;
  double stiffness_Nm_rad = 200.0;
  double neutral_angle_rad = 0.3;
  double damping_Nms_rad = 5.0;

  template <class V> void visit(V& v) {
    v("enabled", enabled, {"-", "a gas strut on the joint", "test: a toy effect"});
    v("stiffness_Nm_rad", stiffness_Nm_rad, {"N m/rad", "the strut's stiffness", "test", kPositive, 1e5});
    v("neutral_angle_rad", neutral_angle_rad, {"rad", "the angle it holds", "test", -1.5, 1.5});
    v("damping_Nms_rad", damping_Nms_rad, {"N m s/rad", "its damping", "test", 0, 1e5});
  }
};

class ToyStrut final : public JointTerm {
 public:
  explicit ToyStrut(const ToyStrutParams& p) : p_(p) {}
  double Torque(double, double q, double qdot) const override {
    return -p_.stiffness_Nm_rad * (q - p_.neutral_angle_rad) - p_.damping_Nms_rad * qdot;
  }
  double RestStiffness(double) const override { return p_.stiffness_Nm_rad; }
  Rates RateBounds(double inv_inertia) const override {
    return {.damping = p_.damping_Nms_rad * inv_inertia, .oscillation = std::sqrt(p_.stiffness_Nm_rad * inv_inertia)};
  }

 private:
  ToyStrutParams p_;
};

const AddedEffect& kToy = RegisterAddedEffect<ToyStrutParams>(
    {.key = "toy_strut", .name = "toy gas strut", .quantity = "toy strut: stiffness / damping", .in_rig = true},
    [](const ToyStrutParams& p, const PlantParams&, Posture) { return std::make_shared<ToyStrut>(p); },
    [](const ToyStrutParams& p) {
      return p.enabled ? fmt::format("{} N m/rad / {} N m s/rad", p.stiffness_Nm_rad, p.damping_Nms_rad) : "off";
    },
    [](const ToyStrutParams& p) -> std::string {  // a rule across two fields, for CheckConsistency
      if (p.damping_Nms_rad > 1e3 * p.stiffness_Nm_rad)
        return fmt::format("damping_Nms_rad: {} N m s/rad is more than 1000 s times the stiffness: a strut is a spring",
                           p.damping_Nms_rad);
      return {};
    });

// A second one, off in the rig, whose factory fails: the joint refuses it when it is switched on.
struct BrokenParams {
  bool enabled = true;
  template <class V> void visit(V& v) { v("enabled", enabled, {"-", "an effect that makes no term", "test"}); }
};
const AddedEffect& kBroken = RegisterAddedEffect<BrokenParams>(
    {.key = "toy_broken", .name = "broken toy", .quantity = "broken toy", .in_rig = false},
    [](const BrokenParams&, const PlantParams&, Posture) { return std::shared_ptr<const JointTerm>(); },
    [](const BrokenParams& p) { return std::string(p.enabled ? "on" : "off"); });

// A table whose visit() forgets its switch: no profile could set it, so it is refused.
struct Switchless {
  bool enabled = false;
  double x = 0;
  template <class V> void visit(V& v) { v("x", x, {"-", "a table without its switch", "test"}); }
};

bool IsRegistered(const AddedEffect& e) {
  for (const AddedEffect* a : AddedEffects())
    if (a == &e) return true;
  return false;
}

// ---- The tests ------------------------------------------------------------------------------

ToyStrutParams& Toy(PlantParams& p) { return p.added.Get<ToyStrutParams>("toy_strut"); }

PlantParams WithToy(const std::string& profile, bool on, double stiffness = 200.0, double damping = 5.0) {
  PlantParams p;
  EXPECT_TRUE(ApplyProfile(p, profile));
  Toy(p) = {on, stiffness, 0.3, damping};
  return p;
}

TEST(AddedEffect, IsInTheTableOfEffectsAndTheProfilesSwitchIt) {
  bool listed = false;
  PlantParams p;
  for (const PlantEffect& e : PlantEffects()) {
    if (e.key != "toy_strut") continue;
    listed = true;
    EXPECT_EQ(e.name, "toy gas strut");
    EXPECT_TRUE(e.is_on(p)) << "the default plant is the rig, and the toy is in it";
    EXPECT_EQ(e.summary(p), "200 N m/rad / 5 N m s/rad");
    e.set_on(p, false);
    EXPECT_FALSE(Toy(p).enabled);
    EXPECT_EQ(e.summary(p), "off");
  }
  EXPECT_TRUE(listed);
  ASSERT_TRUE(ApplyProfile(p, "rig"));
  EXPECT_TRUE(Toy(p).enabled);
  ASSERT_TRUE(ApplyProfile(p, "ideal"));
  EXPECT_FALSE(Toy(p).enabled);
  EXPECT_TRUE(IsRegistered(kToy));
  // An effect not in the rig stays off there, and by default.
  EXPECT_FALSE(PlantParams().added.Get<BrokenParams>("toy_broken").enabled);
  ASSERT_TRUE(ApplyProfile(p, "rig"));
  EXPECT_FALSE(p.added.Get<BrokenParams>("toy_broken").enabled);
}

TEST(AddedEffect, TheReportListsIt) {
  PlantParams p;
  EXPECT_NE(ProfileNote(p).find("toy gas strut on"), std::string::npos) << ProfileNote(p);
  EXPECT_NE(ProfileNote(p).find("broken toy off"), std::string::npos) << ProfileNote(p);
  bool row = false;
  for (const auto& r : PlantTable(p).rows) row = row || (r[0] == "toy strut: stiffness / damping" && r[1] == "200 N m/rad / 5 N m s/rad");
  EXPECT_TRUE(row);
}

TEST(AddedEffect, TheConfigReadsChecksAndPrintsItsTable) {
  StudyConfig c;
  ApplyConfigToml(
      toml::parse("[plant]\nprofile = \"ideal\"\n[plant.toy_strut]\nenabled = true\nstiffness_Nm_rad = 350\n"), "my.toml", c);
  EXPECT_TRUE(Toy(c.plant).enabled);
  EXPECT_EQ(Toy(c.plant).stiffness_Nm_rad, 350.0);
  EXPECT_FALSE(c.plant.hoses.enabled) << "the profile still sets the others";
  EXPECT_EQ(ErrorOf("[plant.toy_strut]\nstiffness_Nm_rad = 0\n"),
            "my.toml: key 'plant.toy_strut.stiffness_Nm_rad': 0 N m/rad is outside the admissible range (0, 100000] (the strut's stiffness)");
  EXPECT_EQ(ErrorOf("[plant.toy_strut]\nstiffnes = 1\n"), "my.toml: key 'plant.toy_strut.stiffnes': unknown key");
  EXPECT_EQ(ErrorOf("[plant.toy_strut]\nstiffness_Nm_rad = 1\ndamping_Nms_rad = 2000\n"),
            "my.toml: key 'plant.toy_strut.damping_Nms_rad': 2000 N m s/rad is more than 1000 s times the stiffness: a "
            "strut is a spring");
  EXPECT_EQ(ErrorOf("[plant.toy_strut]\nenabled = false\nstiffness_Nm_rad = 1\ndamping_Nms_rad = 2000\n"), "")
      << "its rules hold when it is on, as the built-in effects'";
  // `hydroarc config` prints it, and what it prints reads back.
  const std::string printed = ToToml(c);
  EXPECT_NE(printed.find("[plant.toy_strut]"), std::string::npos);
  StudyConfig back;
  ApplyToml(toml::parse(printed), "printed.toml", back);
  EXPECT_EQ(Toy(back.plant).stiffness_Nm_rad, 350.0);
  EXPECT_TRUE(Toy(back.plant).enabled);
}

TEST(AddedEffect, ASweepDrawsItsParameters) {
  const SweepRanges ranges = ParseSweepRanges(
      "[plant.toy_strut.stiffness_Nm_rad]\ndistribution = \"uniform\"\nmin = 100.0\nmax = 300.0\nsource = \"test\"\n",
      "ranges.toml");
  const StudyConfig base;
  std::vector<double> drawn;
  const StudyConfig p0 = DrawPlant(base, ranges, 7, 0, &drawn), p1 = DrawPlant(base, ranges, 7, 1, nullptr);
  ASSERT_EQ(drawn.size(), 1u);
  EXPECT_EQ(p0.plant.added.Get<ToyStrutParams>("toy_strut").stiffness_Nm_rad, drawn[0]);
  EXPECT_GE(drawn[0], 100.0);
  EXPECT_LE(drawn[0], 300.0);
  EXPECT_NE(p0.plant.added.Get<ToyStrutParams>("toy_strut").stiffness_Nm_rad,
            p1.plant.added.Get<ToyStrutParams>("toy_strut").stiffness_Nm_rad);
  EXPECT_THROW(ParseSweepRanges("[plant.toy_strut.stiffness_Nm_rad]\ndistribution = \"uniform\"\nmin = 100.0\n"
                                "max = 2e5\nsource = \"test\"\n", "ranges.toml"),
               ConfigError) << "beyond its admissible range";
}

TEST(AddedEffect, CopiesOfThePlantParametersAreDeep) {
  PlantParams a;
  PlantParams b = a;
  Toy(b).stiffness_Nm_rad = 1.0;
  EXPECT_EQ(Toy(a).stiffness_Nm_rad, 200.0);
  a = b;
  Toy(b).stiffness_Nm_rad = 2.0;
  EXPECT_EQ(Toy(a).stiffness_Nm_rad, 1.0);
}

// Its torque enters the joint's balance on the drive side, and nothing else changes.
void ExpectTheJointFeelsIt(const std::string& profile) {
  const HydraulicJoint on(WithToy(profile, true), Posture::B), off(WithToy(profile, false), Posture::B);
  ASSERT_EQ(on.flexible(), profile == "rig");
  ASSERT_TRUE(on.has_added_effects());
  ASSERT_FALSE(off.has_added_effects());
  JointState x = off.RestState(0.1);
  x[kQdot] = 0.2;
  JointOutputs out;
  const JointState d_on = on.Derivative(0.0, x, 0.5, &out), d_off = off.Derivative(0.0, x, 0.5);
  const double torque = -200.0 * (0.1 - 0.3) - 5.0 * 0.2;  // 39 N m
  EXPECT_DOUBLE_EQ(out.added_Nm, torque);
  const double inertia = on.flexible() ? on.load().turret_inertia_kgm2 : on.load().inertia_kgm2;
  EXPECT_NEAR((d_on[kQdot] - d_off[kQdot]) * inertia, torque, 1e-9 * std::abs(torque)) << profile;
  for (int i = 0; i < kStateSize; ++i) {
    if (i == kQdot || (i == kQLinkDot && !on.flexible())) continue;
    EXPECT_EQ(d_on[i], d_off[i]) << profile << " state " << i;
  }
}

TEST(AddedEffect, ItsTorqueActsOnTheJointOfTheRigidAndOfTheFlexibleArm) {
  ExpectTheJointFeelsIt("ideal");
  ExpectTheJointFeelsIt("rig");
}

TEST(AddedEffect, TheRestStateHoldsItsTorque) {
  for (const char* profile : {"ideal", "rig"}) {
    const HydraulicJoint on(WithToy(profile, true), Posture::A);
    const JointState x = on.RestState(-0.4);  // 0.7 rad from the strut's neutral: 140 N m
    const double inertia = on.flexible() ? on.load().turret_inertia_kgm2 : on.load().inertia_kgm2;
    JointOutputs out;
    const JointState dx = on.Derivative(0.0, x, 0.0, &out);
    EXPECT_NEAR(out.added_Nm, 140.0, 1e-9);
    EXPECT_LT(std::abs(dx[kQdot]) * inertia, 1e-9 * 140.0) << profile;
    // The oil holds it: the load force differs from the rest without the strut by T / x'.
    const HydraulicJoint off(WithToy(profile, false), Posture::A);
    const JointState y = off.RestState(-0.4);
    const double dF = (x[kP1] - y[kP1]) * on.geometry().A1 - (x[kP2] - y[kP2]) * on.geometry().A2;
    EXPECT_NEAR(dF * on.geometry().Lever(-0.4), -140.0, 1e-6) << profile;
  }
}

TEST(AddedEffect, ItsSpringHoldsTheJointAtRestWithTheOil) {
  const HydraulicJoint off(WithToy("rig", false), Posture::B), on(WithToy("rig", true, 5e4), Posture::B);
  EXPECT_DOUBLE_EQ(on.RestStiffness(0.1), off.RestStiffness(0.1) + 5e4);
  EXPECT_GT(on.ModesAtRest(0.1).first_Hz, off.ModesAtRest(0.1).first_Hz) << "a stiffer joint, a higher first mode";
}

TEST(AddedEffect, TheStepControlSeesItsRates) {
  const HydraulicJoint off(WithToy("rig", false), Posture::B);
  const JointState x = off.RestState(0.0);
  const HydraulicJoint::StiffnessSplit base = off.StiffnessParts(x, 0.0);
  const HydraulicJoint mild(WithToy("rig", true), Posture::B);
  EXPECT_EQ(mild.StiffnessParts(x, 0.0).estimated, base.estimated) << "a mild strut is far below the orifices' rates";
  // Its damper adds to friction's damping of the same speed; its spring's frequency bounds the rest.
  const double J1 = off.load().turret_inertia_kgm2;
  const HydraulicJoint stiff(WithToy("rig", true, 1e5, 3e4), Posture::B);
  const HydraulicJoint::StiffnessSplit r = stiff.StiffnessParts(x, 0.0);
  EXPECT_DOUBLE_EQ(r.damping, base.damping + 3e4 / J1);
  EXPECT_GE(r.estimated, std::sqrt(1e5 / J1));
}

TEST(AddedEffect, AStrongDamperIsIntegratedStablyAndConverged) {
  // 800 N m s/rad on the turret: a rate of ~3000-4400 1/s beside friction's, which the step
  // control takes together (RK4 diverges beyond λh = 2.8). The loop cannot follow such a
  // brake (that is physics); the integration must still be stable and converged: four times
  // the steps give the same run to a small fraction of its error.
  StudyConfig c;
  Toy(c.plant) = {true, 200.0, 0.0, 800.0};
  const RunResult r = RunClosedLoop(c, 3, "pid", false);
  c.plant.sampling.substeps = 4;
  const RunResult fine = RunClosedLoop(c, 3, "pid", false);
  ASSERT_FALSE(r.divergence.diverged) << r.divergence.reason;
  EXPECT_GT(r.rk4_steps_per_period, 1.9) << "a step of at most 1.5 / 3000 s: two or more per period";
  EXPECT_NEAR(r.metrics.max_rad, fine.metrics.max_rad, 1e-3 * fine.metrics.max_rad);
  EXPECT_NEAR(r.metrics.mu_rad, fine.metrics.mu_rad, 1e-3 * fine.metrics.mu_rad);
}

TEST(AddedEffect, AClosedLoopRunsWithItAndFeelsIt) {
  StudyConfig c;
  Toy(c.plant).enabled = false;
  const RunResult without = RunClosedLoop(c, 3, "pid", false);
  Toy(c.plant) = {true, 2000.0, 0.0, 50.0};  // a strong strut: 0.35 rad from neutral is 700 N m
  const RunResult with = RunClosedLoop(c, 3, "pid", false);
  ASSERT_FALSE(with.divergence.diverged) << with.divergence.reason;
  EXPECT_GT(with.metrics.mu_rad, 1.2 * without.metrics.mu_rad) << "the strut loads the loop";
}

TEST(AddedEffect, RegistrationRefusesATakenOrMalformedKey) {
  const auto term = [](const ToyStrutParams& p, const PlantParams&, Posture) { return std::make_shared<ToyStrut>(p); };
  const auto summary = [](const ToyStrutParams&) { return std::string("-"); };
  const std::size_t registered = AddedEffects().size();
  for (const char* key : {"toy_strut", "hoses", "sampling", "profile", "", "Toy", "toy.strut"}) {
    EXPECT_THROW(RegisterAddedEffect<ToyStrutParams>({.key = key, .name = "n", .quantity = "q"}, term, summary),
                 std::invalid_argument)
        << "'" << key << "'";
  }
  EXPECT_THROW(RegisterAddedEffect<ToyStrutParams>({.key = "nameless", .quantity = "q"}, term, summary),
               std::invalid_argument);
  EXPECT_THROW(RegisterAddedEffect<ToyStrutParams>({.key = "no_term", .name = "n", .quantity = "q"}, nullptr, summary),
               std::invalid_argument);
  EXPECT_EQ(AddedEffects().size(), registered) << "a refused effect is not registered";
  EXPECT_THROW(RegisterAddedEffect<Switchless>(
                   {.key = "switchless", .name = "n", .quantity = "q"},
                   [](const Switchless&, const PlantParams&, Posture) { return std::shared_ptr<const JointTerm>(); },
                   [](const Switchless&) { return std::string("-"); }),
               std::invalid_argument);
}

TEST(AddedEffect, AJointRefusesAnEffectThatMakesNoTerm) {
  PlantParams p;
  p.added.Get<BrokenParams>("toy_broken").enabled = true;
  EXPECT_THROW(HydraulicJoint(p, Posture::A), std::invalid_argument);
  EXPECT_TRUE(IsRegistered(kBroken));
}

}  // namespace
}  // namespace hydroarc

// ---- From a plug-in (tests/plugins/gas_strut.cpp, effect_key_taken.cpp), in this process ---

namespace hydroarc {
namespace {

TEST(AddedEffectFromAPlugin, IsRegisteredWholeOrNotAtAllAndFeltByTheJoint) {
  const std::size_t before = AddedEffects().size();
  // An effect refused ([plant.hoses] is the plant's): its controller is not registered either.
  EXPECT_THROW(LoadPlugin(HYDROARC_PLUGIN_EFFECT_KEY_TAKEN), std::runtime_error);
  EXPECT_EQ(FindController("taken_key_law"), nullptr);
  EXPECT_EQ(AddedEffects().size(), before);

  const std::vector<std::string> names = LoadPlugin(HYDROARC_PLUGIN_GAS_STRUT);
  EXPECT_EQ(names, std::vector<std::string>{"plant.plugin_strut"});
  EXPECT_EQ(LoadPlugin(HYDROARC_PLUGIN_GAS_STRUT), names) << "a second load returns the first's names";
  ASSERT_EQ(AddedEffects().size(), before + 1) << "and registers nothing";

  PlantParams p;
  EffectTable* strut = p.added.Find("plugin_strut");
  ASSERT_NE(strut, nullptr);
  EXPECT_FALSE(strut->Enabled()) << "not in the rig: the default plant is unchanged";
  strut->Enabled() = true;  // 300 N m/rad about 0 rad (the plug-in's defaults)
  Toy(p).enabled = false;    // this file's own strut, on in the rig
  const HydraulicJoint joint(p, Posture::B);
  ASSERT_TRUE(joint.has_added_effects());
  JointOutputs out;
  (void)joint.Derivative(0.0, joint.RestState(0.1), 0.0, &out);
  EXPECT_NEAR(out.added_Nm, -30.0, 1e-12);
  const PlantParams copy = p;  // the plug-in's table, cloned by the plug-in's code
  EXPECT_TRUE(copy.added.Find("plugin_strut")->Enabled());
}

}  // namespace
}  // namespace hydroarc

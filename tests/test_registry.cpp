// The open registry: a controller registered from outside (as a plug-in does) gets a config
// table with the same checks as the built-in ones, runs in the study, can be tuned, and bad
// entries are refused all or none. Its own binary: registration is global to the process.
#include <gtest/gtest.h>

#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/runner.hpp"
#include "hydroarc/bench/core/tuning.hpp"
#include "hydroarc/bench/reproduce/reproduce.hpp"
#include "hydroarc/reports/report.hpp"

namespace hydroarc {
namespace {

// A proportional law in volts, the smallest controller with a table; an array and a nested
// table test those kinds through the erased interface.
struct Nested {
  double wn_rad_s = 300;
  bool on = true;
  template <class V> void visit(V& v) {
    v("wn_rad_s", wn_rad_s, {"rad/s", "a nested value", "test", 1, 1e5});
    v("on", on, {"-", "a nested switch", "test"});
  }
};
struct GainParams {
  double gain_V_rad = 50.0;
  std::array<double, 2> spare{1.0, 2.0};
  Nested filter;
  template <class V> void visit(V& v) {
    v("gain_V_rad", gain_V_rad, {"V/rad", "proportional gain", "test", 0, 1e4});
    v("spare", spare, {"-", "an array, to test arrays through the interface", "test", 0, 10});
    v.section("filter", filter);
  }
};
std::string CheckConsistency(const GainParams& p) {
  return p.spare[0] <= p.spare[1] ? "" : "spare[0]: must not exceed spare[1]";
}

class Proportional final : public Controller {
 public:
  explicit Proportional(double k) : k_(k) {}
  void Reset(const ControlInput&) override {}
  double Step(const ControlInput& in, ControlLog& log) noexcept override {
    log = {};
    return log.u_V = -k_ * (in.y.q_rad - in.ref.q);
  }

 private:
  double k_;
};

ControllerEntry Entry(std::string name, std::string table = "p_only") {
  return {.name = std::move(name), .label = "P-only", .description = "test", .table = table,
          .make_table = DefaultTable<GainParams>,
          .make = [](const ControllerContext& c) -> std::unique_ptr<Controller> {
            return std::make_unique<Proportional>(c.Params<GainParams>().gain_V_rad);
          },
          .tuning = {{"gain_V_rad", {10, 50}}}};
}

class Registered : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!FindController("p_only")) RegisterController(Entry("p_only"));
  }
};

// "The paper's four" is a fact about the paper, not about where a law is registered: a
// registered controller is not one of them (the report lists its gains as not in the paper).
TEST_F(Registered, OnlyThePapersFourAreThePapers) {
  for (const char* name : {"arc", "drc", "pid", "ffpid"}) EXPECT_TRUE(IsPaperController(name)) << name;
  EXPECT_FALSE(IsPaperController("p_only"));
  EXPECT_FALSE(IsPaperController("arc2"));
  EXPECT_FALSE(IsPaperController(""));
}

TEST_F(Registered, ItsTableIsReadWrittenAndCheckedLikeABuiltIn) {
  StudyConfig c;
  EXPECT_EQ(c.controllers.Get<GainParams>("p_only").gain_V_rad, 50.0);
  EXPECT_NE(ToToml(c).find("[controllers.p_only]\ngain_V_rad = 50.0"), std::string::npos);
  ApplyConfigToml(toml::parse("[controllers.p_only]\ngain_V_rad = 20\nspare = [3, 4]\n"), "t.toml", c);
  EXPECT_EQ(c.controllers.Get<GainParams>("p_only").gain_V_rad, 20.0);
  EXPECT_EQ(c.controllers.Get<GainParams>("p_only").spare[1], 4.0);
  ApplyConfigToml(toml::parse("[controllers.p_only.filter]\nwn_rad_s = 100\non = false\n"), "t.toml", c);
  EXPECT_EQ(c.controllers.Get<GainParams>("p_only").filter.wn_rad_s, 100.0);
  EXPECT_FALSE(c.controllers.Get<GainParams>("p_only").filter.on);
  EXPECT_NE(ToToml(c).find("[controllers.p_only.filter]\nwn_rad_s = 100.0"), std::string::npos);
  auto error = [](const std::string& text) {
    StudyConfig d;
    try {
      ApplyConfigToml(toml::parse(text), "t.toml", d);
      CheckStudyConfig(d, "t.toml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("[controllers.p_only]\ngain_V_rad = -1\n").rfind("t.toml: key 'controllers.p_only.gain_V_rad': -1 V/rad", 0), 0u);
  EXPECT_EQ(error("[controllers.p_only]\nspare = [1]\n"), "t.toml: key 'controllers.p_only.spare': expected an array of 2 numbers");
  EXPECT_EQ(error("[controllers.p_only]\nspare = [5, 4]\n"), "t.toml: key 'controllers.p_only.spare[0]': must not exceed spare[1]");
  EXPECT_EQ(error("[controllers.p_only]\ngain = 1\n"), "t.toml: key 'controllers.p_only.gain': unknown key");
  EXPECT_EQ(error("[controllers.p_only.filter]\nwn_rad_s = 0.5\n").rfind("t.toml: key 'controllers.p_only.filter.wn_rad_s': 0.5 rad/s", 0), 0u);
  EXPECT_EQ(error("[controllers.p_only.filter]\nzz = 1\n"), "t.toml: key 'controllers.p_only.filter.zz': unknown key");
  EXPECT_NE(error("[controllers.nosuch]\nk = 1\n").find("key 'controllers.nosuch': no registered controller reads this table"),
            std::string::npos);
  // A copy is deep: changing it leaves the original.
  StudyConfig copy = c;
  copy.controllers.Get<GainParams>("p_only").gain_V_rad = 7;
  EXPECT_EQ(c.controllers.Get<GainParams>("p_only").gain_V_rad, 20.0);
  EXPECT_THROW(c.controllers.Get<ArcParams>("p_only"), std::logic_error);  // another type
  EXPECT_THROW(c.controllers.Get<GainParams>("nosuch"), std::logic_error);
}

TEST_F(Registered, ItRunsInTheStudyAndItsGainMatters) {
  StudyConfig c;
  const auto names = ControllerNameList();
  ASSERT_EQ(names.back(), "p_only");
  const auto study = RunStudy(c, names, false, 2);
  ASSERT_EQ(study.size(), 4 * names.size());
  EXPECT_EQ(study[names.size() * 2 - 1].controller, "p_only");  // set 2's last run
  const RunResult a = RunClosedLoop(c, 2, "p_only", false);
  EXPECT_EQ(a.metrics.max_rad, study[names.size() * 2 - 1].metrics.max_rad);
  c.controllers.Get<GainParams>("p_only").gain_V_rad = 10;
  const RunResult b = RunClosedLoop(c, 2, "p_only", false);
  EXPECT_FALSE(a.divergence.diverged);
  EXPECT_LT(a.metrics.max_rad, 0.05);
  EXPECT_GT(b.metrics.mu_rad, 1.5 * a.metrics.mu_rad);  // a fifth of the gain: a larger error
}

TEST_F(Registered, TheTuningSearchesItsOwnGrid) {
  const StudyConfig c;
  const TuningResult t = TuneController(c, "p_only", 2);
  ASSERT_EQ(t.candidates.size(), 2u);
  EXPECT_EQ(t.keys, std::vector<std::string>{"gain_V_rad"});
  EXPECT_EQ(t.best.gains, std::vector<double>{50});  // the stiffer of the two
  StudyConfig tuned;
  tuned.controllers.Get<GainParams>("p_only").gain_V_rad = 1;
  ApplyTuning(t, tuned);
  EXPECT_EQ(tuned.controllers.Get<GainParams>("p_only").gain_V_rad, 50.0);
  EXPECT_THROW(TuneController(c, "drc", 1), std::invalid_argument);  // it shares ARC's table: no grid of its own
}

std::string Refusal(std::vector<ControllerEntry> batch) {
  try {
    RegisterControllers(std::move(batch));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

TEST_F(Registered, BadEntriesAreRefusedAllOrNone) {
  const std::size_t before = Registry().size();
  EXPECT_NE(Refusal({Entry("pid", "t1")}).find("controller 'pid': the name is already registered"), std::string::npos);
  EXPECT_NE(Refusal({Entry("Bad-Name", "t2")}).find("a name is 1-32 characters"), std::string::npos);
  EXPECT_NE(Refusal({Entry("other", "arc")}).find("table [controllers.arc] already belongs to 'arc'"), std::string::npos);
  ControllerEntry reader = Entry("reader", "nobody");
  reader.make_table = nullptr;
  reader.tuning.clear();
  EXPECT_NE(Refusal({reader}).find("reads [controllers.nobody], which no registered controller owns"), std::string::npos);
  ControllerEntry badkey = Entry("badkey", "t3");
  badkey.tuning = {{"spare", {1}}};
  EXPECT_NE(Refusal({badkey}).find("tuning key 'spare' is not a real number"), std::string::npos);
  // The first of the batch is fine, the second is not: neither is added.
  EXPECT_NE(Refusal({Entry("good", "t4"), Entry("good", "t5")}).find("already registered"), std::string::npos);
  EXPECT_EQ(Registry().size(), before);
  EXPECT_EQ(FindController("good"), nullptr);
  // A later entry of a batch may read an earlier one's table.
  ControllerEntry sharer = Entry("sharer", "t6");
  sharer.make_table = nullptr;
  sharer.tuning.clear();
  EXPECT_EQ(Refusal({Entry("owner", "t6"), sharer}), "");
  EXPECT_EQ(Registry().size(), before + 2);
  ControllerEntry label = Entry("labelled", "t7");
  label.label = "P, only";  // would split the report's CSV headers
  EXPECT_NE(Refusal({label}).find("its label may not hold"), std::string::npos);
}

TEST_F(Registered, AnEntryOutlivesLaterRegistrations) {
  const ControllerEntry* arc = FindController("arc");
  const std::string* name = &arc->name;
  for (int i = 0; i < 50; ++i) RegisterController(Entry("many" + std::to_string(i), "many" + std::to_string(i)));
  EXPECT_EQ(FindController("arc"), arc);  // appended, never moved
  EXPECT_EQ(*name, "arc");
}

TEST_F(Registered, AConfigMadeBeforeARegistrationIsRefusedNotCrashed) {
  const StudyConfig before;  // holds no table of what follows
  RegisterController(Entry("late", "late_table"));
  try {
    RunStudy(before, ControllerNameList(), false, 2);
    FAIL() << "expected a refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("controller 'late' reads [controllers.late_table], which this config lacks"),
              std::string::npos) << e.what();
  }
  // A worker that throws (here: a factory without its table) reaches the caller too.
  EXPECT_THROW(ParallelFor(8, 2, [&](std::size_t i) { if (i == 5) RunClosedLoop(before, 1, "late", false); }),
               std::logic_error);
}

// What an identification gives goes through each entry's own hook: ARC's θ̂(0) (and so DRC's,
// which reads ARC's table), a registered model-based law's table, nothing of a law without one.
TEST_F(Registered, TheSeedHookGivesTheIdentificationToEachControllerThatTakesIt) {
  ControllerEntry seeded = Entry("seeded", "seeded_table");
  seeded.tuning.clear();
  seeded.seed = [](ControllerTable& t, const IdentifiedPlant& id) {
    TableValue<GainParams>(t).gain_V_rad = 1.0 / id.theta[0];  // J, as a law with a model would take it
  };
  RegisterController(seeded);
  StudyConfig c;
  const StudyConfig before = c;
  const IdentifiedPlant id{{2.0, 60.0, 10.0, 0.5, 1.4e9, 0.0, 0.0}};
  SeedControllers(c.controllers, id);
  EXPECT_EQ(c.controllers.Get<ArcParams>("arc").theta0, id.theta);
  EXPECT_EQ(c.controllers.Get<GainParams>("seeded_table").gain_V_rad, 0.5);
  EXPECT_EQ(c.controllers.Get<GainParams>("p_only").gain_V_rad, 50.0);  // no hook: untouched
  EXPECT_EQ(c.controllers.Get<PidParams>("pid").kp_V_rad, before.controllers.Get<PidParams>("pid").kp_V_rad);
  // DRC is ARC with Γ = 0 and ARC's table, so its seed is ARC's: the same first command.
  const RunResult arc = RunClosedLoop(c, 1, "arc", true), drc = RunClosedLoop(c, 1, "drc", true);
  EXPECT_EQ(arc.trace.front().u_V, drc.trace.front().u_V);
  EXPECT_NE(arc.metrics.mu_rad, RunClosedLoop(before, 1, "arc", false).metrics.mu_rad);

  // A config made before the entry lacks its table: skipped, not a crash.
  const StudyConfig old = before;
  RegisterController(Entry("seeded_late", "seeded_late_table"));
  StudyConfig o = old;
  EXPECT_NO_THROW(SeedControllers(o.controllers, id));

  ControllerEntry reader = Entry("seed_reader", "seeded_table");
  reader.make_table = nullptr;
  reader.tuning.clear();
  reader.seed = seeded.seed;
  EXPECT_NE(Refusal({reader}).find("only the owner of a table can be seeded"), std::string::npos);
}

// A fifth law registered in the tree, as a built-in one would be: the report's gains table lists
// its table's values under its label, marked "not in the paper", after the paper's four, and the
// default study's title names it so; none of the paper's four is so marked.
TEST_F(Registered, AFifthControllerIsInTheGainsTableAsNotInThePaper) {
  ControllerEntry fifth = Entry("fifth", "fifth_table");
  fifth.label = "Fifth";
  RegisterController(fifth);
  const StudyConfig c;
  const reports::Table t = GainsTable(c, c, c);
  std::size_t fifth_rows = 0, first_fifth = t.rows.size(), last_paper = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& row = t.rows[i];
    ASSERT_EQ(row.size(), t.header.size());
    if (row[0] == "Fifth (not in the paper)") {
      ++fifth_rows;
      first_fifth = std::min(first_fifth, i);
      if (row[1] == "gain_V_rad") {
        EXPECT_EQ(row[3], "50");  // its default, as the config holds it
        EXPECT_EQ(row[4], "V/rad");
      }
      EXPECT_EQ(row[2], "-");  // the paper has no value for it
    }
    for (const char* paper : {"ARC", "DRC", "PID", "FF-PID"})
      EXPECT_NE(row[0], std::string(paper) + " (not in the paper)");
    if (row[0].starts_with("ARC") || row[0].starts_with("PID") || row[0].starts_with("FF-PID")) last_paper = i;
  }
  EXPECT_EQ(fifth_rows, 4u);  // gain_V_rad, spare, filter.wn_rad_s, filter.on
  EXPECT_GT(first_fifth, last_paper);
  const std::string note = NotInThePaperNote();
  EXPECT_NE(note.find("Fifth"), std::string::npos) << note;
  EXPECT_NE(note.find("(not in the paper) with its own defaults"), std::string::npos) << note;
  EXPECT_EQ(note.find("ARC"), std::string::npos) << note;
}

TEST(NullFactory, IsRefusedWhenBuilt) {
  RegisterController({.name = "null_factory", .make = [](const ControllerContext&) -> std::unique_ptr<Controller> {
                        return nullptr;
                      }});
  const StudyConfig c;
  const ActuatorModel m = ActuatorModel::FromModel(c.model);
  EXPECT_THROW(MakeController(*FindController("null_factory"), c.controllers, m, 10, 1e-3), std::logic_error);
}

}  // namespace
}  // namespace hydroarc

#include "hydroarc/controllers/registry.hpp"

#include <algorithm>

#include "hydroarc/controllers/adrc.hpp"
#include "hydroarc/controllers/arc.hpp"
#include "hydroarc/controllers/eso_backstepping.hpp"
#include "hydroarc/controllers/pid.hpp"
#include "hydroarc/controllers/pressure_feedback.hpp"

namespace hydroarc {

namespace {

// Each family's tuning grid contains the paper's values (where they are usable) and spans about
// two decades around them; its extremes bound the population tuning's search. The optimum must
// lie inside (a best value on an edge means the grid is to be widened).
std::deque<ControllerEntry> BuiltIns() {
  std::deque<ControllerEntry> e;
  e.push_back({"arc", "ARC", "adaptive robust control (paper, Section 3)", "arc", DefaultTable<ArcParams>,
               [](const ControllerContext& c) -> std::unique_ptr<Controller> {
                 return std::make_unique<ArcController>(c.Params<ArcParams>(), c.model, c.period_s);
               },
               // k1, k2s1, k3s1 (1/s), the scale of Γ and that of Γ1..Γ4 on top of it (-); the
               // paper's 80, 60, 60, 1, 1 are on the grid. The scales are axes because the adaptation
               // of θ1..θ4 at the paper's rate drives 17-30 Hz limit cycles on some plants (the links'
               // first mode) that DRC, with the same gains, does not have, while that of θ6, θ7 alone
               // holds them (controllers/README.md).
               {{"k1", {80, 120, 160, 200, 240, 320, 480, 720, 960}},
                {"k2s1", {15, 30, 60, 100, 150, 250, 400, 600}},
                {"k3s1", {10, 30, 60, 100, 200, 400}},
                {"gamma_scale", {0.001, 0.01, 0.1, 1, 3}},
                {"gamma_mech_scale", {0.001, 0.01, 0.1, 1, 3}}},
               // θ̂(0) is the identified θ: ARC starts where the identification left it.
               [](ControllerTable& t, const IdentifiedPlant& id) { TableValue<ArcParams>(t).theta0 = id.theta; }});
  e.push_back({"drc", "DRC", "deterministic robust control: ARC with Γ = 0", "arc", nullptr,
               [](const ControllerContext& c) -> std::unique_ptr<Controller> {
                 ArcParams p = c.Params<ArcParams>();
                 p.gamma.fill(0.0);
                 return std::make_unique<ArcController>(p, c.model, c.period_s);
               },
               {}});
  e.push_back({"pid", "PID", "PID on the angle error, volts out", "pid", DefaultTable<PidParams>,
               [](const ControllerContext& c) -> std::unique_ptr<Controller> {
                 return std::make_unique<PidController>(c.Params<PidParams>(), c.command_limit_V, c.period_s);
               },
               {{"kp_V_rad", {10, 20, 40, 70, 100, 150, 200}},
                {"ti_s", {0.003, 0.005, 0.01, 0.02, 0.05, 0.1, 0.3, 1.2}},
                {"td_s", {0, 0.003, 0.01, 0.03}}}});
  e.push_back({"ffpid", "FF-PID", "velocity feedforward + PID in flow, through the valve inverse (26)", "ffpid",
               DefaultTable<FfPidParams>,
               [](const ControllerContext& c) -> std::unique_ptr<Controller> {
                 return std::make_unique<FfPidController>(c.Params<FfPidParams>(), c.model, c.command_limit_V,
                                                          c.period_s);
               },
               // Kp2 (m^2/(s rad)), Ti2, Td2 (s); the paper's 0.005, 2.4, 0.006 are on it
               {{"kp_m2_s_rad", {0.005, 0.01, 0.02, 0.04, 0.06, 0.08, 0.1}},
                {"ti_s", {0.003, 0.005, 0.01, 0.02, 0.05, 0.1, 0.3, 2.4}},
                {"td_s", {0, 0.003, 0.006, 0.03}}}});
  // ARC with Γ as the paper prints it: the same law and table type, a table of its own whose
  // population tuning searches k1, k2s1, k3s1 alone. Beside "arc" (whose tuning also scales
  // Γ, to 11% and Γ1..Γ4 to 0.16% of the paper's), so that the law and its throttled
  // adaptation can be told apart (issue 36). Not the paper's tuning, so not among its four.
  e.push_back({"arcpg", "ARC (paper Γ)", "ARC with the paper's Γ, only k1, k2s1, k3s1 tuned; not the paper's tuning",
               "arcpg", DefaultTable<ArcParams>,
               [](const ControllerContext& c) -> std::unique_ptr<Controller> {
                 return std::make_unique<ArcController>(c.Params<ArcParams>(), c.model, c.period_s);
               },
               {{"k1", {80, 120, 160, 200, 240, 320, 480, 720, 960}},
                {"k2s1", {15, 30, 60, 100, 150, 250, 400, 600}},
                {"k3s1", {10, 30, 60, 100, 200, 400}}},
               [](ControllerTable& t, const IdentifiedPlant& id) { TableValue<ArcParams>(t).theta0 = id.theta; }});
  // Not in the paper (issue 24): the laws the hydraulic-servo literature compares with ARC.
  // Four axes (λ = 8) or three (λ = 7), so that 112 evaluations are whole generations for every
  // family (test PopulationTuning.EveryBuiltInFamilyHasTheSameBudgetAndPlants); every grid
  // positive, so that each axis is searched on a log scale, and every observer axis below the
  // Nyquist rate π/T of the default 1 kHz.
  e.push_back({"esobs", "ESO-BS", "ESO-based output-feedback backstepping (Yao, Jiao & Ma 2014), not in the paper",
               "esobs", DefaultTable<EsoBacksteppingParams>,
               [](const ControllerContext& c) -> std::unique_ptr<Controller> {
                 return std::make_unique<EsoBacksteppingController>(c.Params<EsoBacksteppingParams>(), c.model,
                                                                    c.command_limit_V, c.period_s);
               },
               // k1, k2, k3 (1/s), ω_o (rad/s)
               {{"k1", {5, 10, 20, 40, 80, 160, 320}},
                {"k2", {10, 20, 40, 80, 160, 320, 640}},
                {"k3", {10, 20, 40, 80, 160, 320, 640, 1280}},  // widened: the first round's optimum sat at 320
                {"observer_bandwidth_rad_s", {25, 50, 100, 200, 400, 800}}},
               // J, D_f/J and βe from the identification, as ARC's θ̂(0).
               [](ControllerTable& t, const IdentifiedPlant& id) {
                 auto& p = TableValue<EsoBacksteppingParams>(t);
                 p.inertia_kg_m2 = 1.0 / id.theta[0];
                 p.viscous_1_s = id.theta[1];
                 p.bulk_modulus_Pa = id.theta[4];
               }});
  e.push_back({"adrc", "ADRC", "linear ADRC (Gao 2003) through the valve flow inverse (26), not in the paper", "adrc",
               DefaultTable<AdrcParams>,
               [](const ControllerContext& c) -> std::unique_ptr<Controller> {
                 return std::make_unique<AdrcController>(c.Params<AdrcParams>(), c.model, c.command_limit_V,
                                                         c.period_s);
               },
               // ω_c, ω_o (rad/s) and b0's scale (-): the three knobs of LADRC
               {{"controller_bandwidth_rad_s", {2.5, 5, 10, 20, 40, 80, 160}},
                {"observer_bandwidth_rad_s", {10, 20, 40, 80, 160, 320, 640, 1280}},
                {"b0_scale", {0.5, 0.7, 1, 1.4, 2}}}});
  e.push_back({"pfpi", "PF-PI", "PI with velocity feedforward and high-passed load-pressure feedback, not in the paper",
               "pfpi", DefaultTable<PressureFeedbackParams>,
               [](const ControllerContext& c) -> std::unique_ptr<Controller> {
                 return std::make_unique<PressureFeedbackController>(c.Params<PressureFeedbackParams>(), c.model,
                                                                     c.command_limit_V, c.period_s);
               },
               // Kp (m^2/(s rad)), Ti (s), K_p (m^2/(s Pa)), ω_p (rad/s)
               {{"kp_m2_s_rad", {0.005, 0.01, 0.02, 0.04, 0.08}},
                {"ti_s", {0.005, 0.01, 0.02, 0.05, 0.1, 0.3}},
                {"pressure_gain_m2_s_Pa", {1e-11, 3e-11, 1e-10, 3e-10, 1e-9}},
                {"pressure_corner_rad_s", {3, 10, 30, 100, 300}}}});
  return e;
}

std::deque<ControllerEntry>& MutableRegistry() {
  static std::deque<ControllerEntry> entries = BuiltIns();
  return entries;
}

// Is `key` a real number of the table? (The tuning sets it.)
class RealKeyFinder final : public ParamVisitor {
 public:
  explicit RealKeyFinder(std::string_view key) : key_(key) {}
  void operator()(std::string_view k, double&, const ParamMeta&) override { found_ = found_ || k == key_; }
  void operator()(std::string_view, int&, const ParamMeta&) override {}
  void operator()(std::string_view, bool&, const ParamMeta&) override {}
  void operator()(std::string_view, std::string&, const ParamMeta&) override {}
  void operator()(std::string_view, std::span<double>, const ParamMeta&) override {}
  void group(std::string_view, ParamGroup&) override {}  // tuning keys are top-level
  bool found() const { return found_; }

 private:
  std::string_view key_;
  bool found_ = false;
};

bool ValidName(std::string_view n) {
  if (n.empty() || n.size() > 32 || n[0] < 'a' || n[0] > 'z') return false;
  return std::all_of(n.begin(), n.end(), [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

}  // namespace

const std::deque<ControllerEntry>& Registry() { return MutableRegistry(); }

void RegisterControllers(std::vector<ControllerEntry> batch) {
  // Checked against the registry and the batch's earlier entries, then appended: all or none,
  // and no existing entry moves.
  std::vector<const ControllerEntry*> view;
  for (const auto& k : Registry()) view.push_back(&k);
  for (const ControllerEntry& e : batch) {
    auto refuse = [&](const std::string& why) {
      throw std::invalid_argument("controller '" + e.name + "': " + why);
    };
    std::string known;
    for (const auto* k : view) known += (known.empty() ? "" : ", ") + k->name;
    if (!ValidName(e.name)) refuse("a name is 1-32 characters of a-z, 0-9 and _, starting with a letter");
    for (const auto* k : view)
      if (k->name == e.name) refuse("the name is already registered (known: " + known + ")");
    if (e.label.find_first_of("\n\r\",'") != std::string::npos)
      refuse("its label may not hold a newline, '\"', ',' or '\'' (it heads CSV columns and figure keys)");
    if (e.description.find_first_of("\n\r\"") != std::string::npos)
      refuse("its description may not hold a newline or '\"'");
    if (!e.make) refuse("no factory (make)");
    if (!e.table.empty() && !ValidName(e.table)) refuse("table '" + e.table + "' is not a valid key");
    const ControllerEntry* owner = nullptr;
    for (const auto* k : view)
      if (k->make_table && !e.table.empty() && k->table == e.table) owner = k;
    if (e.make_table && e.table.empty()) refuse("make_table given without a table name");
    if (e.make_table && owner) refuse("table [controllers." + e.table + "] already belongs to '" + owner->name + "'");
    if (!e.make_table && !e.table.empty() && !owner)
      refuse("it reads [controllers." + e.table + "], which no registered controller owns (give make_table)");
    if (e.make_table && !e.make_table()) refuse("make_table returned no table");
    if (e.seed && !e.make_table) refuse("only the owner of a table can be seeded (seed without make_table)");
    if (!e.tuning.empty()) {
      if (!e.make_table) refuse("only the owner of a table can declare its tuning grid");
      const auto table = e.make_table();
      for (const auto& axis : e.tuning) {
        RealKeyFinder finder(axis.key);
        table->VisitErased(finder);
        if (!finder.found()) refuse("tuning key '" + axis.key + "' is not a real number of [controllers." + e.table + "]");
        if (axis.values.empty()) refuse("tuning key '" + axis.key + "' has no values");
      }
    }
    view.push_back(&e);
  }
  for (ControllerEntry& e : batch) MutableRegistry().push_back(std::move(e));
}

void RegisterController(ControllerEntry e) {
  std::vector<ControllerEntry> batch;
  batch.push_back(std::move(e));
  RegisterControllers(std::move(batch));
}

const ControllerEntry* FindController(std::string_view name) {
  for (const auto& e : Registry())
    if (e.name == name) return &e;
  return nullptr;
}

const ControllerEntry& ControllerNamed(std::string_view name) {
  if (const ControllerEntry* e = FindController(name)) return *e;
  throw std::invalid_argument("unknown controller '" + std::string(name) + "' (known: " + ControllerNames() + ")");
}

void SeedControllers(ControllerParams& params, const IdentifiedPlant& identified) {
  for (const auto& e : Registry())
    if (e.seed)
      if (ControllerTable* t = params.Find(e.table)) e.seed(*t, identified);
}

bool IsPaperController(std::string_view name) {
  // By name, not by "registered here": a law added to BuiltIns() is still not the paper's.
  // (reports/claims.hpp's IsPaperFamily is the report's copy: reports/ may not include this.)
  return name == "arc" || name == "drc" || name == "pid" || name == "ffpid";
}

std::vector<std::string> ControllerNameList() {
  std::vector<std::string> names;
  for (const auto& e : Registry()) names.push_back(e.name);
  return names;
}

std::string ControllerNames() {
  std::string s;
  for (const auto& e : Registry()) s += (s.empty() ? "" : ", ") + e.name;
  return s;
}

std::unique_ptr<Controller> MakeController(const ControllerEntry& e, const ControllerParams& params,
                                           const ActuatorModel& model, double command_limit_V, double period_s) {
  const ControllerTable* table = nullptr;
  if (!e.table.empty()) {
    table = params.Find(e.table);
    if (!table)
      throw std::logic_error("controller '" + e.name + "': no [controllers." + e.table +
                             "] in this config (was it registered after the config was made?)");
  }
  auto controller = e.make({table, model, command_limit_V, period_s});
  if (!controller) throw std::logic_error("controller '" + e.name + "': its factory returned no controller");
  return controller;
}

std::string ControllerLabel(const ControllerEntry& e) { return e.label.empty() ? e.name : e.label; }

// ---- ControllerParams ----

ControllerParams::ControllerParams() {
  for (const auto& e : Registry())
    if (e.make_table) tables_.emplace_back(e.table, e.make_table());
}

ControllerParams::ControllerParams(const ControllerParams& o) {
  tables_.reserve(o.tables_.size());
  for (const auto& [name, t] : o.tables_) tables_.emplace_back(name, t->Clone());
}

ControllerParams& ControllerParams::operator=(const ControllerParams& o) {
  if (this != &o) {
    ControllerParams copy(o);
    tables_ = std::move(copy.tables_);
  }
  return *this;
}

const ControllerTable* ControllerParams::Find(std::string_view table) const {
  for (const auto& [name, t] : tables_)
    if (name == table) return t.get();
  return nullptr;
}

ControllerTable* ControllerParams::Find(std::string_view table) {
  return const_cast<ControllerTable*>(static_cast<const ControllerParams*>(this)->Find(table));
}

const ControllerTable& ControllerParams::At(std::string_view table) const {
  const ControllerTable* t = Find(table);
  if (!t)
    throw std::logic_error("no [controllers." + std::string(table) +
                           "] table in this config (was its controller registered after the config was made?)");
  return *t;
}

std::string ControllerParams::Check(double period_s) const {
  for (const auto& [name, t] : tables_)
    if (std::string e = t->Check(period_s); !e.empty()) return name + "." + e;
  return {};
}

}  // namespace hydroarc

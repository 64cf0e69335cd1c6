#pragma once
// Effects added to the joint by one registration: a torque on the joint (a spring, a damper,
// a cable carrier, a gas strut...) with its own [plant.KEY] table. Every PlantParams made
// afterwards carries the table (`hydroarc config` prints it, a config file sets it, a sweep's
// ranges may draw it), the profiles switch it, the report lists it (PlantEffects), and
// HydraulicJoint adds its torque to the joint's balance, holds it in the rest state and takes
// its rate into the step control. So a new effect of this kind is its own file and one
// RegisterAddedEffect call (plant/README.md, "Adding an effect"); tests/test_added_effect.cpp
// adds one so. An effect with a state of its own (a chamber, a spool) is built in: it takes a
// slot of state.hpp, as the state is one fixed-size vector for the 1 kHz loop's sake.

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>
#include <utility>
#include <vector>

#include "hydroarc/common/param.hpp"

namespace hydroarc {

struct PlantParams;
enum class Posture;  // posture.hpp

/// An added effect's parameters behind an interface; EffectTableOf<P> makes one of any struct
/// P with visit() and a `bool enabled` switch.
class EffectTable : public ParamGroup {
 public:
  virtual std::unique_ptr<EffectTable> Clone() const = 0;
  virtual bool& Enabled() = 0;
  virtual const bool& Enabled() const = 0;
  virtual const std::type_info& Type() const = 0;
};

template <class P> class EffectTableOf final : public EffectTable {
 public:
  P value{};
  void VisitErased(ParamVisitor& v) override { value.visit(v); }
  std::unique_ptr<EffectTable> Clone() const override { return std::make_unique<EffectTableOf>(*this); }
  bool& Enabled() override { return value.enabled; }
  const bool& Enabled() const override { return value.enabled; }
  const std::type_info& Type() const override { return typeid(P); }
};

/// What an added effect puts on the joint, built once per joint from the joint's own copy of
/// its table (copy what you need: the table goes with the joint), maybe on several threads at
/// once (a sweep's). make_term reads the PlantParams it is given as data: a plug-in's copy of
/// the plant's code does not know the program's registered effects. The state lives in
/// JointState, so one term serves any number of runs.
class JointTerm {
 public:
  virtual ~JointTerm() = default;
  /// Its torque on the joint at time t (s), drive-side angle q (rad) and speed q̇ (rad/s),
  /// N m, positive towards positive q. Runs inside the control step: no allocation, no throw.
  virtual double Torque(double t, double q, double qdot) const = 0;
  /// Bounds of the rates it adds (1/s) on a joint of inertia 1/inv_inertia (kg m²), for the
  /// step control: `damping`, max |∂T/∂q̇| inv_inertia (added to friction's damping of the same
  /// speed); `oscillation`, (max |∂T/∂q| inv_inertia)^½ (a spring's frequency, rad/s).
  struct Rates {
    double damping = 0, oscillation = 0;
  };
  /// None by default: a torque that depends on neither q nor q̇.
  virtual Rates RateBounds(double /*inv_inertia*/) const { return {}; }
  /// Its stiffness at rest at q (N m/rad), −∂T/∂q at q̇ = 0, t = 0: part of the stiffness
  /// holding the joint (HydraulicJoint::RestStiffness, the modes at rest). 0 by default.
  virtual double RestStiffness(double /*q*/) const { return 0.0; }
};

/// One registered effect: how the report names it and how a joint gets its term.
struct AddedEffect {
  std::string key{};       ///< its table, [plant.KEY]; not a table PlantParams has already
  std::string name{};      ///< in the report's profile note: "cable carrier"
  std::string quantity{};  ///< the report's plant-table row
  std::string unit{};      ///< of that row's value ("" where mixed)
  bool in_rig = false;     ///< on in the "rig" profile (and so by default); every effect is off in "ideal"
  std::function<std::unique_ptr<EffectTable>()> make_table{};
  /// Its term for a joint of these parameters in this posture (called only when enabled).
  std::function<std::shared_ptr<const JointTerm>(const EffectTable&, const PlantParams&, Posture)> make_term{};
  /// The report's value: the parameters when on, what stands in for it when off.
  std::function<std::string(const EffectTable&)> summary{};
  /// Rules across its fields that the ranges cannot say: "" when consistent, else
  /// "field: reason" (CheckConsistency names the key). May be empty.
  std::function<std::string(const EffectTable&)> check{};
};

/// Registers an effect with parameters P (a struct of its file's anonymous namespace: its
/// typeid tells its tables apart; visit(), which must visit its `bool enabled` as
/// "enabled"; a new PlantParams sets it to `in_rig`, the default plant being the rig). `check`,
/// if given, is called by CheckConsistency for the effect's rules across fields. Throws
/// std::invalid_argument for a key that is not a bare lower-case TOML key, a key PlantParams or
/// an earlier effect has, an empty name or quantity, a missing function, or a visit() without
/// the switch. Register before the PlantParams that should carry the table are made (in the
/// tree's RegisterInTreeEffects, or at the start of a program), from one thread, while no other
/// thread reads the registry (makes a PlantParams or a HydraulicJoint, calls PlantEffects or
/// ApplyProfile), and not from within an effect's own functions; entries are never removed.
template <class P>
const AddedEffect& RegisterAddedEffect(
    AddedEffect info, std::function<std::shared_ptr<const JointTerm>(const P&, const PlantParams&, Posture)> make_term,
    std::function<std::string(const P&)> summary, std::function<std::string(const P&)> check = {});

/// The entry RegisterAddedEffect<P> registers, made but not registered: what a plug-in hands to
/// PluginRegistrar::AddEffect (hydroarc/controllers/plugin.hpp). Throws std::invalid_argument
/// for a missing make_term or summary.
template <class P>
AddedEffect MakeAddedEffect(
    AddedEffect info, std::function<std::shared_ptr<const JointTerm>(const P&, const PlantParams&, Posture)> make_term,
    std::function<std::string(const P&)> summary, std::function<std::string(const P&)> check = {});

/// Made entries checked together (for the reasons above, a key taken by another of them
/// included) and room made for them, registered only by CommitAddedEffects, which cannot fail:
/// the plug-in loader prepares a plug-in's effects, registers its controllers (all or none),
/// then commits, so that a plug-in is registered whole or not at all.
class PreparedAddedEffects {
 private:
  friend PreparedAddedEffects PrepareAddedEffects(std::vector<AddedEffect> entries);
  friend void CommitAddedEffects(PreparedAddedEffects prepared) noexcept;
  std::vector<std::unique_ptr<const AddedEffect>> entries_;
};
/// Throws std::invalid_argument for the first entry refused, registering nothing.
PreparedAddedEffects PrepareAddedEffects(std::vector<AddedEffect> entries);
/// Registers what PrepareAddedEffects accepted; call it before anything else registers.
void CommitAddedEffects(PreparedAddedEffects prepared) noexcept;

/// Every registered effect, in the order of registration.
const std::vector<const AddedEffect*>& AddedEffects();

/// The registered effects' tables of one PlantParams, in registration order. A default
/// constructed one holds every table registered at that moment; copies are deep.
class AddedEffectTables {
 public:
  AddedEffectTables();
  // Copies only (a move copies too): a PlantParams moved from keeps every table.
  AddedEffectTables(const AddedEffectTables& o);
  AddedEffectTables& operator=(const AddedEffectTables& o);

  /// nullptr if this set has no such table (it was registered after the set was made).
  const EffectTable* Find(std::string_view key) const;
  EffectTable* Find(std::string_view key);
  /// The same, or std::logic_error: these parameters were made before the effect was registered.
  const EffectTable& At(std::string_view key) const;
  EffectTable& At(std::string_view key) { return const_cast<EffectTable&>(std::as_const(*this).At(key)); }
  /// The table's struct; throws std::logic_error for an unknown key or another type.
  template <class P> const P& Get(std::string_view key) const;
  template <class P> P& Get(std::string_view key) { return const_cast<P&>(std::as_const(*this).Get<P>(key)); }

  template <class V> void visit(V& v) {
    for (auto& [key, table] : tables_) v.section(key, *table);
  }

 private:
  std::vector<std::pair<std::string, std::unique_ptr<EffectTable>>> tables_;
};

// ---------------------------------------------------------------------------------------------

namespace detail {
const AddedEffect& RegisterAddedEffect(AddedEffect entry);
/// Registers the tree's own added effects (plant/src/effects.cpp); called once, on the first
/// look at the registry.
void RegisterInTreeEffects();
}  // namespace detail

template <class P>
AddedEffect MakeAddedEffect(
    AddedEffect info, std::function<std::shared_ptr<const JointTerm>(const P&, const PlantParams&, Posture)> make_term,
    std::function<std::string(const P&)> summary, std::function<std::string(const P&)> check) {
  if (!make_term || !summary) throw std::invalid_argument("added effect '" + info.key + "': a function is missing");
  const auto value = [](const EffectTable& t) -> const P& {
    if (t.Type() != typeid(P)) throw std::logic_error("added effect table of another type");
    return static_cast<const EffectTableOf<P>&>(t).value;
  };
  info.make_table = [] { return std::make_unique<EffectTableOf<P>>(); };
  info.make_term = [make_term, value](const EffectTable& t, const PlantParams& p, Posture posture) {
    return make_term(value(t), p, posture);
  };
  info.summary = [summary, value](const EffectTable& t) { return summary(value(t)); };
  if (check) info.check = [check, value](const EffectTable& t) { return check(value(t)); };
  return info;
}

template <class P>
const AddedEffect& RegisterAddedEffect(
    AddedEffect info, std::function<std::shared_ptr<const JointTerm>(const P&, const PlantParams&, Posture)> make_term,
    std::function<std::string(const P&)> summary, std::function<std::string(const P&)> check) {
  return detail::RegisterAddedEffect(
      MakeAddedEffect<P>(std::move(info), std::move(make_term), std::move(summary), std::move(check)));
}

template <class P> const P& AddedEffectTables::Get(std::string_view key) const {
  const EffectTable* t = Find(key);
  if (!t) throw std::logic_error("no added effect table '" + std::string(key) + "'");
  if (t->Type() != typeid(P))
    throw std::logic_error("added effect table '" + std::string(key) + "' holds another type");
  return static_cast<const EffectTableOf<P>*>(t)->value;
}

}  // namespace hydroarc

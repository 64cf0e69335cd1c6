#include "hydroarc/plant/added_effect.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>

#include "hydroarc/plant/params.hpp"

namespace hydroarc {

namespace {

// The registry, never destroyed: PlantEffect's strings point into its entries, and a static
// object's destructor may still read them.
std::vector<std::unique_ptr<const AddedEffect>>& Entries() {
  static auto* entries = new std::vector<std::unique_ptr<const AddedEffect>>;
  return *entries;
}

std::vector<const AddedEffect*>& Listed() {
  static auto* listed = new std::vector<const AddedEffect*>;
  return *listed;
}

// The tree's own added effects are registered on the first look at the registry, from any
// thread (the others wait). Their registration looks again (to check its key against a
// PlantParams); that look, from the same thread, sees the effects registered so far. An
// in-tree entry that is refused is a defect of the tree, fatal with its message: every
// program and test stops on it.
void RegisterInTreeOnce() {
  static std::once_flag once;
  thread_local bool registering = false;
  if (registering) return;
  registering = true;
  std::call_once(once, [] {
    try {
      detail::RegisterInTreeEffects();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hydroarc: plant/src/effects.cpp: an in-tree effect is refused: %s\n", e.what());
      std::abort();
    }
  });
  registering = false;
}

// Whether a table's visit() visits its own switch as "enabled".
class SwitchFinder final : public ParamVisitor {
 public:
  explicit SwitchFinder(const bool* wanted) : wanted_(wanted) {}
  void operator()(std::string_view, double&, const ParamMeta&) override {}
  void operator()(std::string_view, int&, const ParamMeta&) override {}
  void operator()(std::string_view key, bool& v, const ParamMeta&) override {
    found = found || (key == "enabled" && &v == wanted_);
  }
  void operator()(std::string_view, std::string&, const ParamMeta&) override {}
  void operator()(std::string_view, std::span<double>, const ParamMeta&) override {}
  void group(std::string_view, ParamGroup&) override {}
  bool found = false;

 private:
  const bool* wanted_;
};

// The keys of PlantParams' own fields and tables, which an effect's table may not shadow.
class KeyCollector {
 public:
  template <class T> void operator()(std::string_view key, T&, const ParamMeta&) { keys.emplace_back(key); }
  template <class T> void section(std::string_view key, T&) { keys.emplace_back(key); }
  std::vector<std::string> keys;
};

bool IsTomlBareKey(std::string_view key) {
  return !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// Throws std::invalid_argument if `entry` cannot be registered beside the effects registered
// so far and the keys in `also_taken` (a batch's earlier entries).
void Check(const AddedEffect& entry, const std::vector<std::string>& also_taken) {
  const auto refuse = [&](const std::string& why) {
    throw std::invalid_argument("added effect '" + entry.key + "': " + why);
  };
  if (!IsTomlBareKey(entry.key)) refuse("its key must be lower-case letters, digits and '_'");
  if (entry.name.empty() || entry.quantity.empty()) refuse("the report needs its name and its quantity");
  if (!entry.make_table || !entry.make_term || !entry.summary) refuse("a function is missing");
  PlantParams p;  // holds the effects registered so far
  KeyCollector keys;
  p.visit(keys);
  keys.keys.insert(keys.keys.end(), also_taken.begin(), also_taken.end());
  if (std::find(keys.keys.begin(), keys.keys.end(), entry.key) != keys.keys.end())
    refuse("[plant." + entry.key + "] is taken");
  const std::unique_ptr<EffectTable> table = entry.make_table();
  if (!table) refuse("make_table returned no table");
  SwitchFinder finder(&table->Enabled());
  table->VisitErased(finder);
  if (!finder.found) refuse("its visit() does not visit its switch as \"enabled\"");
}

const AddedEffect& Add(AddedEffect entry) {
  Entries().push_back(std::make_unique<const AddedEffect>(std::move(entry)));
  Listed().push_back(Entries().back().get());
  return *Entries().back();
}

}  // namespace

namespace detail {

const AddedEffect& RegisterAddedEffect(AddedEffect entry) {
  RegisterInTreeOnce();  // the tree's effects first, whoever registers
  Check(entry, {});
  return Add(std::move(entry));
}

}  // namespace detail

PreparedAddedEffects PrepareAddedEffects(std::vector<AddedEffect> entries) {
  RegisterInTreeOnce();
  PreparedAddedEffects prepared;
  std::vector<std::string> batch;
  for (AddedEffect& e : entries) {
    Check(e, batch);
    batch.push_back(e.key);
    prepared.entries_.push_back(std::make_unique<const AddedEffect>(std::move(e)));
  }
  // Room now, so that the commit's push_backs cannot throw.
  Entries().reserve(Entries().size() + prepared.entries_.size());
  Listed().reserve(Listed().size() + prepared.entries_.size());
  return prepared;
}

void CommitAddedEffects(PreparedAddedEffects prepared) noexcept {
  for (auto& e : prepared.entries_) {
    Listed().push_back(e.get());
    Entries().push_back(std::move(e));
  }
}

const std::vector<const AddedEffect*>& AddedEffects() {
  RegisterInTreeOnce();
  return Listed();
}

AddedEffectTables::AddedEffectTables() {
  for (const AddedEffect* e : AddedEffects()) {
    tables_.emplace_back(e->key, e->make_table());
    tables_.back().second->Enabled() = e->in_rig;  // the default plant is the rig
  }
}

AddedEffectTables::AddedEffectTables(const AddedEffectTables& o) {
  tables_.reserve(o.tables_.size());
  for (const auto& [key, table] : o.tables_) tables_.emplace_back(key, table->Clone());
}

AddedEffectTables& AddedEffectTables::operator=(const AddedEffectTables& o) {
  if (this != &o) {
    AddedEffectTables copy(o);  // all or nothing: a failed copy leaves this as it was
    tables_.swap(copy.tables_);
  }
  return *this;
}

const EffectTable* AddedEffectTables::Find(std::string_view key) const {
  for (const auto& [k, table] : tables_)
    if (k == key) return table.get();
  return nullptr;
}

const EffectTable& AddedEffectTables::At(std::string_view key) const {
  const EffectTable* t = Find(key);
  if (!t) throw std::logic_error("plant parameters made before effect '" + std::string(key) + "' was registered");
  return *t;
}

EffectTable* AddedEffectTables::Find(std::string_view key) {
  return const_cast<EffectTable*>(std::as_const(*this).Find(key));
}

}  // namespace hydroarc

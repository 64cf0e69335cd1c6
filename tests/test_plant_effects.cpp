// The table of the rig's switchable effects (plant/effects.hpp) against the parameters
// themselves: every `enabled` switch of PlantParams is an entry, each entry names its own
// table, and the profiles set exactly the entries' switches. A new effect with a switch but
// no entry (so that no profile, report line or note knows it) fails here.
#include <map>
#include <type_traits>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "hydroarc/plant/effects.hpp"
#include "hydroarc/plant/params.hpp"

namespace hydroarc {
namespace {

// [plant.KEY] → a pointer to that table's `enabled`, for every table that has one.
class SwitchFinder {
 public:
  template <class T> void operator()(std::string_view key, T& value, const ParamMeta&) {
    if constexpr (std::is_same_v<T, bool>)
      if (key == "enabled") switches[section_] = &value;
  }
  template <class T> void section(std::string_view key, T& sub) {
    const std::string outer = section_;
    section_ = outer.empty() ? std::string(key) : outer + "." + std::string(key);
    sub.visit(*this);
    section_ = outer;
  }
  std::map<std::string, bool*> switches;

 private:
  std::string section_;
};

std::map<std::string, bool*> SwitchesOf(PlantParams& p) {
  SwitchFinder f;
  p.visit(f);
  return f.switches;
}

TEST(PlantEffects, EverySwitchOfThePlantIsListed) {
  PlantParams p;
  const std::map<std::string, bool*> switches = SwitchesOf(p);
  ASSERT_FALSE(switches.empty());
  for (const auto& [key, on] : switches) {
    bool listed = false;
    for (const PlantEffect& e : PlantEffects()) listed = listed || e.key == key;
    EXPECT_TRUE(listed) << "[plant." << key << "] has an `enabled` switch that plant/src/effects.cpp does not list";
  }
  // Each entry reads and sets the switch of the table it names, and only that one.
  for (const PlantEffect& e : PlantEffects()) {
    const auto it = switches.find(std::string(e.key));
    ASSERT_NE(it, switches.end()) << e.key << " names no table with a switch";
    for (const bool value : {false, true, false}) {
      for (const auto& [key, on] : switches) *on = true;
      e.set_on(p, value);
      EXPECT_EQ(*it->second, value) << e.key;
      EXPECT_EQ(e.is_on(p), value) << e.key;
      for (const auto& [key, on] : switches) {
        if (key != e.key) {
          EXPECT_TRUE(*on) << e.key << " also switched " << key;
        }
      }
    }
    EXPECT_FALSE(e.name.empty());
    EXPECT_FALSE(e.quantity.empty());
    EXPECT_FALSE(e.summary(p).empty());
  }
}

TEST(PlantEffects, TheProfilesSetTheListedSwitches) {
  PlantParams p;
  ASSERT_TRUE(ApplyProfile(p, "ideal"));
  for (const PlantEffect& e : PlantEffects()) EXPECT_FALSE(e.is_on(p)) << e.key;
  ASSERT_TRUE(ApplyProfile(p, "rig"));
  for (const PlantEffect& e : PlantEffects()) EXPECT_EQ(e.is_on(p), e.in_rig) << e.key;
  // The default plant is the rig.
  const PlantParams rig;
  for (const PlantEffect& e : PlantEffects()) EXPECT_EQ(e.is_on(rig), e.in_rig) << e.key;
  EXPECT_FALSE(ApplyProfile(p, "lab"));
}

}  // namespace
}  // namespace hydroarc

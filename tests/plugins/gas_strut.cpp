// A plug-in that adds a plant effect, no controller: a gas strut on the joint (a spring about
// a neutral angle), its [plant.plugin_strut] table configured like any other.
#include <cmath>
#include <memory>
#include <string>

#include "hydroarc/controllers/plugin.hpp"

namespace {

struct StrutParams {
  bool enabled = false;
  double stiffness_Nm_rad = 300.0;
  double neutral_angle_rad = 0.0;
  template <class V> void visit(V& v) {
    v("enabled", enabled, {"-", "a gas strut on the joint (a plug-in's effect)", "tests/plugins/gas_strut.cpp"});
    v("stiffness_Nm_rad", stiffness_Nm_rad, {"N m/rad", "its stiffness", "test", hydroarc::kPositive, 1e5});
    v("neutral_angle_rad", neutral_angle_rad, {"rad", "the angle it holds", "test", -1.5, 1.5});
  }
};

class Strut final : public hydroarc::JointTerm {
 public:
  explicit Strut(const StrutParams& p) : p_(p) {}
  double Torque(double, double q, double) const override { return -p_.stiffness_Nm_rad * (q - p_.neutral_angle_rad); }
  Rates RateBounds(double inv_inertia) const override { return {0.0, std::sqrt(p_.stiffness_Nm_rad * inv_inertia)}; }
  double RestStiffness(double) const override { return p_.stiffness_Nm_rad; }

 private:
  StrutParams p_;
};

void Register(hydroarc::PluginRegistrar& r) {
  r.AddEffect(hydroarc::MakeAddedEffect<StrutParams>(
      {.key = "plugin_strut", .name = "plug-in gas strut", .quantity = "plug-in strut: stiffness", .unit = "N m/rad"},
      [](const StrutParams& p, const hydroarc::PlantParams&, hydroarc::Posture) { return std::make_shared<Strut>(p); },
      [](const StrutParams& p) { return p.enabled ? std::to_string(p.stiffness_Nm_rad) : std::string("off"); }));
}

}  // namespace

HYDROARC_PLUGIN(Register)

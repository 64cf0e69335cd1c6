#include "hydroarc/bench/study_config.hpp"

#include <stdexcept>

#include "hydroarc/bench/config_io.hpp"

namespace hydroarc {

void CheckStudyConfig(const StudyConfig& c, const std::string& origin) {
  RangeChecker checker;
  StudyConfig copy = c;
  copy.visit(checker);
  if (!checker.ok()) throw ConfigError(fmt::format("{}: key '{}': {}", origin, checker.key(), checker.reason()));
  // Each part reports "key: reason" relative to its own section.
  const std::pair<const char*, std::string> checks[] = {
      {"plant.", CheckConsistency(c.plant)},
      {"model.", CheckConsistency(c.model)},
      {"trajectories.", CheckConsistency(c.trajectories.p2p)},
      {"trajectories.", CheckConsistency(c.trajectories.sine)},
      {"controllers.", CheckConsistency(c.controllers.arc)}};
  for (const auto& [prefix, e] : checks) {
    if (e.empty()) continue;
    const auto colon = e.find(':');
    throw ConfigError(fmt::format("{}: key '{}{}': {}", origin, prefix, e.substr(0, colon), e.substr(colon + 2)));
  }
}

StudyConfig LoadStudyConfig(const std::string& path) {
  StudyConfig c;
  if (!path.empty()) {
    const toml::table t = ParseTomlFile(path);
    ApplyToml(t, path, c);
  }
  CheckStudyConfig(c, path.empty() ? "defaults" : path);
  return c;
}

void ApplyOverlay(StudyConfig& c, const std::string& path) {
  const toml::table t = ParseTomlFile(path);
  StudyConfig copy = c;
  ApplyToml(t, path, copy);
  CheckStudyConfig(copy, path);
  c = copy;
}

const ExperimentSet& SetById(int id) {
  static const ExperimentSet sets[kNumSets] = {
      {1, "p2p", Posture::A}, {2, "p2p", Posture::B}, {3, "sine", Posture::A}, {4, "sine", Posture::B}};
  if (id < 1 || id > kNumSets) throw std::out_of_range("set must be 1, 2, 3 or 4");
  return sets[id - 1];
}

}  // namespace hydroarc

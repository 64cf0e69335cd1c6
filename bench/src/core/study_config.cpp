#include "hydroarc/bench/core/study_config.hpp"

#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/controllers/dead_band.hpp"
#include "configs_toml.hpp"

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
      {"model.", CheckConsistency(DeadBandInverse::Of(c.model))},
      {"trajectories.", CheckConsistency(c.trajectories.p2p)},
      {"trajectories.", CheckConsistency(c.trajectories.sine)},
      {"controllers.", c.controllers.Check(c.plant.sampling.period_s)}};
  for (const auto& [prefix, e] : checks) {
    if (e.empty()) continue;
    const auto colon = e.find(':');
    throw ConfigError(fmt::format("{}: key '{}{}': {}", origin, prefix, e.substr(0, colon), e.substr(colon + 2)));
  }
}

namespace {
// A file that names a plant profile starts from that profile's switches; its other keys
// then apply on top (so `profile = "ideal"` with one effect switched back on works).
void ApplyProfileOf(const toml::table& t, const std::string& file, StudyConfig& c) {
  const toml::node* node = t.at_path("plant.profile").node();
  if (!node) return;
  const auto name = node->value_exact<std::string>();
  if (!name) throw ConfigError(fmt::format("{}: key 'plant.profile': expected a string", file));
  if (!ApplyProfile(c.plant, *name))
    throw ConfigError(fmt::format("{}: key 'plant.profile': '{}' is not {}", file, *name, kProfiles));
}
}  // namespace

void ApplyConfigToml(const toml::table& t, const std::string& file, StudyConfig& c) {
  // A table of a controller that is not registered: say so (the reader would only say "unknown key").
  if (const toml::table* tables = t["controllers"].as_table())
    for (auto&& [name, node] : *tables) {
      (void)node;
      if (!c.controllers.Find(name.str())) {
        std::string known;
        for (const auto& e : Registry())
          if (e.make_table) known += (known.empty() ? "" : ", ") + e.table;
        throw ConfigError(fmt::format("{}: key 'controllers.{}': no registered controller reads this table (tables: "
                                      "{}); a plug-in's table needs its --plugin", file, name.str(), known));
      }
    }
  StudyConfig copy = c;
  ApplyProfileOf(t, file, copy);
  ApplyToml(t, file, copy);
  c = copy;
}

StudyConfig LoadStudyConfig(const std::string& path) {
  return LoadStudyConfig(path.empty() ? std::vector<std::string>{} : std::vector<std::string>{path});
}

const char* ShippedConfigText(std::string_view name) {
  static const std::pair<std::string_view, const char*> shipped[] = {
      {"population_tuned.toml", k_population_tuned_toml},
      {"population_tuned_no_inverse.toml", k_population_tuned_no_inverse_toml},
      {"one_plant.toml", k_one_plant_toml},
      {"paper_gains.toml", k_paper_gains_toml},           {"ideal_profile.toml", k_ideal_profile_toml},
      {"ideal_first_study.toml", k_ideal_first_study_toml}, {"sweep_ranges.toml", k_sweep_ranges_toml},
      {"tuning_spread.csv", k_tuning_spread_csv}};
  for (const auto& [file, text] : shipped)
    if (file == name) return text;
  throw std::invalid_argument(fmt::format("no shipped config named '{}'", name));
}

StudyConfig WithShippedConfig(StudyConfig c, std::string_view name) {
  const std::string file = "bench/configs/" + std::string(name);
  ApplyConfigToml(ParseToml(ShippedConfigText(name), file), file, c);
  CheckStudyConfig(c, file);
  return c;
}

StudyConfig DefaultStudyConfig() { return WithShippedConfig(StudyConfig{}, "population_tuned.toml"); }

StudyConfig LoadStudyConfig(const std::vector<std::string>& paths) {
  StudyConfig c = DefaultStudyConfig();
  for (const std::string& path : paths) ApplyConfigToml(ParseTomlFile(path), path, c);
  CheckStudyConfig(c, ConfigFilesName(paths));
  return c;
}

std::string ConfigFilesName(const std::vector<std::string>& paths) {
  return paths.empty() ? "defaults" : fmt::format("{}", fmt::join(paths, " + "));
}

void ApplyOverlay(StudyConfig& c, const std::string& path) {
  StudyConfig copy = c;
  ApplyConfigToml(ParseTomlFile(path), path, copy);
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

#pragma once
// The whole configuration of a study: the plant, the references, the controllers' gains.
// The structs hold the library's values (the one-plant gains); the programs start from
// DefaultStudyConfig() (the shipped population-tuned gains on top); a TOML file overrides any subset.

#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "hydroarc/controllers/arc.hpp"  // the built-in tables, for controllers.Get<ArcParams>("arc")
#include "hydroarc/controllers/pid.hpp"
#include "hydroarc/controllers/registry.hpp"
#include "hydroarc/identification/identification.hpp"
#include "hydroarc/plant/actuator_model.hpp"
#include "hydroarc/plant/params.hpp"
#include "hydroarc/plant/posture.hpp"
#include "hydroarc/trajectories/trajectory.hpp"

namespace hydroarc {

struct StudyConfig {
  PlantParams plant;   ///< the truth: what is simulated
  ModelParams model;   ///< what the controllers and the identification are told of it
  TrajectoryParams trajectories;
  ControllerParams controllers;
  ExcitationParams identification;

  template <class V> void visit(V& v) {
    v.section("plant", plant);
    v.section("model", model);
    v.section("trajectories", trajectories);
    v.section("controllers", controllers);
    v.section("identification", identification);
  }
};

/// The programs' defaults (every command without --config, Python's hydroarc.Config()): the
/// structs' values with the shipped population-tuned gains of every family on top
/// (bench/configs/population_tuned.toml, written by `make tune`, embedded at build time). The
/// structs' own gains are the one-plant grid's (bench/configs/one_plant.toml), which fail on
/// held-out plants: a program never starts from them unless a config asks.
StudyConfig DefaultStudyConfig();
/// The shipped configs, embedded at build time, by file name (e.g. "one_plant.toml"), as
/// bench/configs/ holds them (and tuning_spread.csv, empty until make tune-spread wrote it);
/// throws std::invalid_argument for a name not shipped.
const char* ShippedConfigText(std::string_view name);
/// `c` with a shipped config on top (checked as a file is).
StudyConfig WithShippedConfig(StudyConfig c, std::string_view name);

/// The defaults, overridden by `path` when it is non-empty. Throws ConfigError naming the file,
/// the key and the reason (unknown key, wrong type, out of range, inconsistent values).
StudyConfig LoadStudyConfig(const std::string& path);
/// The defaults, overridden by each file of `paths` in turn (a later file wins over an earlier
/// one, as the shipped gains and a plant change of one's own: `--config A --config B`). Each
/// file's keys are checked as it is read; the rules across fields once, on the result.
StudyConfig LoadStudyConfig(const std::vector<std::string>& paths);
/// How messages name the files LoadStudyConfig read: "A + B", or "defaults" for none.
std::string ConfigFilesName(const std::vector<std::string>& paths);

/// Applies a parsed TOML table to `c` (a `plant.profile` key first sets that profile's
/// switches), all or nothing; throws ConfigError naming `file`, the key and the reason.
void ApplyConfigToml(const toml::table& t, const std::string& file, StudyConfig& c);

/// Applies a further overlay (e.g. the --identified file) on top of `c`, checked the same way.
void ApplyOverlay(StudyConfig& c, const std::string& path);

/// The cross-field checks of every part; throws ConfigError with `origin` as the file.
void CheckStudyConfig(const StudyConfig& c, const std::string& origin);

/// The paper's four sets (Table 1).
struct ExperimentSet {
  int id;                 ///< 1..4
  const char* trajectory; ///< "p2p" or "sine"
  Posture posture;
};
const ExperimentSet& SetById(int id);  ///< id in 1..4, else throws std::out_of_range
inline constexpr int kNumSets = 4;

}  // namespace hydroarc

#pragma once
// Options the two programs share (`hydroarc` and `hydroarc_mpi`), declared once (CLI11): the
// integer ranges, --plugin, and the options of `sweep` with the spec they make. Private to the
// two programs (the libraries do not link CLI11).

#include <concepts>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "hydroarc/bench/core/integers.hpp"
#include "hydroarc/bench/core/plugins.hpp"
#include "hydroarc/bench/population/sweep.hpp"

namespace hydroarc {

struct SweepArgs {
  std::size_t plants = 0;
  std::int64_t seed = 1;
  std::string ranges, out, shard = "0/1";
  std::vector<std::string> config;
  unsigned threads = 0;
  bool quiet = false;
  std::vector<std::string> plugins;
};

/// Every integer option of the two programs goes through this, as a transform: the whole
/// argument, in decimal, within [lo, hi], or refused with the range. The text is rewritten to
/// its canonical decimal before CLI11 converts it, since CLI11 reads a leading 0 as octal
/// (`--seed 010` would run seed 8).
template <std::integral T> CLI::Validator IntegerIn(T lo, T hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) {
        const std::optional<T> v = ToInteger(text, lo, hi);
        if (!v) return IntegerRefusal(text, lo, hi);
        text = fmt::format("{}", *v);
        return std::string();
      },
      fmt::format("INT in [{}, {}]", lo, hi));
}
/// The accepted ranges, shared by both programs. A seed or count is written to a TOML file
/// (sweep.toml, gains.toml), whose integers are int64.
inline CLI::Validator SeedRange() { return IntegerIn(std::int64_t{0}, kTomlIntegerMax); }
inline CLI::Validator CountRange(std::size_t lo = 0) { return IntegerIn(lo, static_cast<std::size_t>(kTomlIntegerMax)); }
/// More threads than this is a typing error: a thread that cannot be made would end the process.
inline constexpr unsigned kMaxThreads = 1024;
inline CLI::Validator ThreadsRange() { return IntegerIn(0u, kMaxThreads); }
inline CLI::Validator PopulationRange() { return IntegerIn(std::size_t{1}, std::size_t{100000}); }

/// --plugin, repeatable: shared libraries whose controllers and plant effects join the registered ones.
inline void AddPluginOption(CLI::App* app, std::vector<std::string>& plugins) {
  app->add_option("--plugin", plugins,
                  "load controllers (and plant effects) from this plug-in (a shared library; repeatable)");
}

/// Loads each plug-in; the first refusal throws, naming its path and reason.
inline void LoadPlugins(const std::vector<std::string>& plugins) {
  for (const auto& p : plugins) LoadPlugin(p);
}

/// --config, repeatable: the files are read in turn, a later one overriding an earlier one
/// (LoadStudyConfig), so a plant change of one's own goes on top of the shipped gains.
inline CLI::Option* AddConfigOption(CLI::App* app, std::vector<std::string>& paths,
                                    const std::string& what = "TOML config") {
  return app->add_option("--config", paths,
                         what + " over the defaults, which hold every family's shipped population-tuned gains "
                                "(bench/configs/population_tuned.toml; the one-plant gains: bench/configs/one_plant.toml); "
                                "repeatable: a later file overrides an earlier one")
      ->check(CLI::ExistingFile);
}

/// `with_shard`: hydroarc_mpi shards by rank itself.
inline void AddSweepOptions(CLI::App* app, SweepArgs& a, bool with_shard) {
  app->add_option("--plants", a.plants, "number of plants N")->required()->transform(CountRange(1));
  app->add_option("--seed", a.seed, "the sweep's seed S: plant k is a function of (S, k)")->transform(SeedRange());
  app->add_option("--ranges", a.ranges, "ranges file (default: the shipped bench/configs/sweep_ranges.toml)")
      ->check(CLI::ExistingFile);
  AddConfigOption(app, a.config, "TOML config every plant starts from");
  app->add_option("--threads", a.threads, "worker threads (0: all cores)")->transform(ThreadsRange());
  if (with_shard)
    app->add_option("--shard", a.shard, "run part K of N (0 <= K < N) of the plants; join the parts with sweep-merge");
  app->add_option("--out", a.out, "output directory")->required();
  app->add_flag("--quiet", a.quiet, "no progress line on stderr");
  AddPluginOption(app, a.plugins);
}

/// Every input checked (plug-ins, config, ranges, seed, plants) before anything is written.
inline SweepSpec SweepSpecOf(const SweepArgs& a) {
  LoadPlugins(a.plugins);  // first: a config may set a plug-in's table
  return MakeSweepSpecFromFile(LoadStudyConfig(a.config), a.ranges, static_cast<std::uint64_t>(a.seed), a.plants);
}

}  // namespace hydroarc

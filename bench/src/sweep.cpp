#include "hydroarc/bench/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "hydroarc/bench/config_io.hpp"
#include "hydroarc/bench/files.hpp"
#include "hydroarc/bench/identify.hpp"
#include "hydroarc/bench/integers.hpp"
#include "hydroarc/bench/outputs.hpp"
#include "hydroarc/bench/plugins.hpp"
#include "hydroarc/reports/atomic_file.hpp"
#include "hydroarc/reports/sweep.hpp"
#include "configs_toml.hpp"

namespace hydroarc {

namespace {

namespace fs = std::filesystem;


std::string SpecToml(const SweepSpec& s) {
  toml::array plugins;
  for (const std::string& p : LoadedPlugins()) plugins.push_back(p);
  std::ostringstream plugins_toml;
  plugins_toml << plugins;
  return fmt::format(
      "# hydroarc sweep. Replay a run: hydroarc run --sweep DIR --plant K --set S --controller C\n"
      "# base.toml is the config every plant starts from, ranges.toml what is drawn.\n"
      "seed = {}\nplants = {}\ncontrollers = [\"{}\"]\ndigest = \"{}\"\n"
      "# The build that ran it: a merge takes parts of one build only (another may differ in the last bits).\n"
      "built = \"{}\"\n"
      "# The plug-ins it loaded: a replay or a merge needs the same --plugin.\n"
      "plugins = {}\n",
      s.seed, s.plants, fmt::join(s.controllers, "\", \""), s.digest, BuildId(), plugins_toml.str());
}

std::string Digest(const SweepSpec& s) {
  const std::string all = fmt::format("{}\n--\n{}\n--\n{} {} {}", s.base_toml, s.ranges_toml, s.seed, s.plants,
                                      fmt::join(s.controllers, ","));
  return fmt::format("{:016x}", Fnv1a(all));
}

StudyConfig ParseBase(const std::string& text, const std::string& file) {
  const toml::table t = ParseToml(text, file);
  StudyConfig c;
  ApplyConfigToml(t, file, c);
  CheckStudyConfig(c, file);
  return c;
}

std::string PlantsHeader(const SweepSpec& s) {
  std::string h = "plant,noise_seed";
  for (const SweepParameter& p : s.ranges.parameters) h += "," + p.key;
  return h + ",identification,J_hat_kgm2,Df_hat_Nms_rad,f_hat_Nm,D1n_hat_Nm,note\n";
}
constexpr const char* kRunsHeader = "plant,set,controller,mu_rad,max_rad,sigma_rad,rms_rad,mean_e_rad,limit_cycle,oscillation_Hz,oscillation_amp_rad,status,reason\n";

struct PlantRows {
  std::string plants, runs, error;
};

PlantRows RunPlant(const SweepSpec& spec, std::size_t k) {
  PlantRows out;
  std::vector<double> drawn;
  std::string identification;
  std::array<double, 4> est{};
  const int noise_seed = PlantNoiseSeed(spec.seed, k);
  StudyConfig c;
  try {
    c = SweepPlant(spec, k, &drawn, &identification, &est);
  } catch (const ConfigError& e) {  // an inconsistent draw: reported with its values, not run
    out.plants = fmt::format("{},{}", k, noise_seed);
    for (double v : drawn) out.plants += fmt::format(",{}", v);
    out.plants += fmt::format(",invalid,nan,nan,nan,nan,{}\n", CsvField(e.what()));
    return out;
  }
  out.plants = fmt::format("{},{}", k, noise_seed);
  for (double v : drawn) out.plants += fmt::format(",{}", v);
  const bool ok = identification == "ok";
  out.plants += fmt::format(",{},{},{},{},{},{}\n", ok ? "ok" : "refused", est[0], est[1], est[2], est[3],
                            CsvField(ok ? "" : identification));
  for (int set = 1; set <= kNumSets; ++set)
    for (const std::string& name : spec.controllers) {
      const RunResult r = RunClosedLoop(c, set, name, false);
      const Metrics& m = r.metrics;
      const Oscillation& o = r.oscillation;
      out.runs += fmt::format("{},{},{},{},{},{},{},{},{:d},{:.4g},{:.4g},{},{}\n", k, set, name, m.mu_rad, m.max_rad,
                              m.sigma_rad, m.rms_rad, m.mean_e_rad, o.limit_cycle, o.frequency_Hz, o.amplitude_rad,
                              r.divergence.diverged ? "diverged" : "ok",
                              CsvField(r.divergence.diverged ? fmt::format("at {:.3f} s: {}", r.divergence.time_s,
                                                                         r.divergence.reason)
                                                           : ""));
    }
  return out;
}

class Progress {
 public:
  Progress(std::size_t total, bool on) : total_(total), on_(on), tty_(isatty(fileno(stderr)) != 0) {}
  void Update(std::size_t done) {
    if (!on_) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const bool last = done == total_;
    if (!last && elapsed - printed_ < (tty_ ? 0.5 : 10.0)) return;
    printed_ = elapsed;
    const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
    const double left = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
    fmt::print(stderr, "{}sweep: {} of {} plants, {:.2f} plants/s, {:.0f} s left{}", tty_ ? "\r" : "", done, total_, rate,
               left, tty_ && !last ? "" : "\n");
    std::fflush(stderr);
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::size_t total_;
  bool on_, tty_;
  Clock::time_point start_ = Clock::now();
  double printed_ = -1e9;
};

void WriteWhole(const fs::path& path, const std::string& text) {
  WriteFileAtomically(path, [&](std::ostream& os) { os << text; });
}

}  // namespace

const char* DefaultSweepRanges() { return k_sweep_ranges_toml; }

const char* BuildId() { return HYDROARC_BUILD; }

SweepSpec MakeSweepSpec(const StudyConfig& base, const std::string& ranges_toml, const std::string& ranges_file,
                        std::uint64_t seed, std::size_t plants) {
  if (plants == 0) throw std::invalid_argument("--plants: a sweep needs at least one plant");
  if (seed > static_cast<std::uint64_t>(INT64_MAX)) throw std::invalid_argument("--seed: at most 2^63 - 1");
  SweepSpec s;
  s.base_toml = ToToml(base, false);
  s.base = ParseBase(s.base_toml, "base.toml");  // what a replay will read back
  s.ranges_toml = ranges_toml;
  s.ranges = ParseSweepRanges(s.ranges_toml, ranges_file);
  s.seed = seed;
  s.plants = plants;
  s.controllers = ControllerNameList();
  CheckControllersOf(base, s.controllers);
  s.digest = Digest(s);
  return s;
}

SweepSpec MakeSweepSpecFromFile(const StudyConfig& base, const std::string& ranges_path, std::uint64_t seed,
                                std::size_t plants) {
  return ranges_path.empty()
             ? MakeSweepSpec(base, DefaultSweepRanges(), "bench/configs/sweep_ranges.toml (built in)", seed, plants)
             : MakeSweepSpec(base, ReadTomlText(ranges_path), ranges_path, seed, plants);
}

SweepSpec ReadSweepSpec(const fs::path& dir) {
  const fs::path spec_path = dir / "sweep.toml";
  toml::table t;
  try {
    t = ParseTomlFile(spec_path.string());
  } catch (const ConfigError& e) {
    throw ConfigError(fmt::format("{} (is {} a sweep's directory?)", e.what(), dir.string()));
  }
  SweepSpec s;
  const auto seed = t["seed"].value<std::int64_t>();
  const auto plants = t["plants"].value<std::int64_t>();
  const auto digest = t["digest"].value<std::string>();
  const toml::array* controllers = t["controllers"].as_array();
  if (!seed || *seed < 0) throw ConfigError(fmt::format("{}: key 'seed': missing or negative", spec_path.string()));
  if (!plants || *plants <= 0) throw ConfigError(fmt::format("{}: key 'plants': missing or not positive", spec_path.string()));
  if (!digest) throw ConfigError(fmt::format("{}: key 'digest': missing", spec_path.string()));
  if (!controllers) throw ConfigError(fmt::format("{}: key 'controllers': missing", spec_path.string()));
  s.built = t["built"].value_or(std::string());
  for (const auto& c : *controllers) s.controllers.push_back(c.value_or(std::string()));
  std::string plugins;
  if (const toml::array* p = t["plugins"].as_array())
    for (const auto& e : *p) plugins += " --plugin " + e.value_or(std::string());
  for (const std::string& c : s.controllers)  // before base.toml, which holds their tables
    if (!FindController(c))
      throw ConfigError(fmt::format("{}: key 'controllers': '{}' is not a registered controller (known: {}); a sweep "
                                    "run with a plug-in needs its --plugin here too{}",
                                    spec_path.string(), c, ControllerNames(),
                                    plugins.empty() ? "" : " (it was run with" + plugins + ")"));
  s.seed = static_cast<std::uint64_t>(*seed);
  s.plants = static_cast<std::size_t>(*plants);
  s.base_toml = ReadTextFile(dir / "base.toml");
  s.base = ParseBase(s.base_toml, (dir / "base.toml").string());
  s.ranges_toml = ReadTextFile(dir / "ranges.toml");
  s.ranges = ParseSweepRanges(s.ranges_toml, (dir / "ranges.toml").string());
  s.digest = Digest(s);
  if (s.digest != *digest)
    throw ConfigError(fmt::format("{}: key 'digest': {} does not match base.toml, ranges.toml and the keys ({}): the "
                                  "directory was edited",
                                  spec_path.string(), *digest, s.digest));
  return s;
}

Shard ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos)
    throw std::invalid_argument(fmt::format("--shard: '{}' is not K/N with integers 0 <= K < N", text));
  // N as shard.toml records it (an int64), K below it.
  Shard s;
  s.count = static_cast<std::size_t>(
      ParseInteger(std::string_view(text).substr(slash + 1), "--shard N", std::int64_t{1}, kTomlIntegerMax));
  s.index = static_cast<std::size_t>(
      ParseInteger(std::string_view(text).substr(0, slash), "--shard K", std::int64_t{0}, kTomlIntegerMax));
  if (s.index >= s.count)
    throw std::invalid_argument(fmt::format("--shard: '{}': K = {} must be below N = {} (shards are numbered from 0)", text,
                                            s.index, s.count));
  return s;
}

StudyConfig SweepPlant(const SweepSpec& spec, std::size_t k, std::vector<double>* drawn, std::string* identification,
                       std::array<double, 4>* estimate) {
  StudyConfig c = DrawPlant(spec.base, spec.ranges, spec.seed, k, drawn);
  const Seed seed = SeedFromIdentification(c, std::nullopt, "ols", Fits::kSeedOnly);
  c.controllers.Get<ArcParams>("arc").theta0 = seed.theta0;
  if (identification) *identification = seed.identified ? "ok" : seed.refused;
  if (estimate) {
    const double nan = std::nan("");
    *estimate = seed.identified ? std::array<double, 4>{seed.identified->ols.J, seed.identified->ols.D,
                                                        seed.identified->ols.f, seed.identified->ols.offset_Nm}
                                : std::array<double, 4>{nan, nan, nan, nan};
  }
  return c;
}

std::size_t RunSweep(const SweepSpec& spec, const SweepOptions& o, const fs::path& dir) {
  const std::size_t first = o.shard.first(spec.plants), end = o.shard.end(spec.plants);
  const OutputLock lock(dir);  // a second sweep into `dir` is refused while this one runs
  // A previous sweep's files go first: a failure below must not leave its rows beside this spec.
  for (const char* stale : {"plants.csv", "runs.csv", "summary.csv", "claims.csv", "sensitivities.csv", "shard.toml"})
    fs::remove(dir / stale);
  WriteWhole(dir / "sweep.toml", SpecToml(spec));
  WriteWhole(dir / "base.toml", spec.base_toml);
  WriteWhole(dir / "ranges.toml", spec.ranges_toml);
  WriteWhole(dir / "controllers.csv", ControllersCsv(spec.controllers));
  // Streamed, block by block; a failure (a plant's, a full disk's) removes both partial files.
  reports::AtomicFile plants(dir / "plants.csv"), runs(dir / "runs.csv");
  plants.Write(PlantsHeader(spec));
  runs.Write(kRunsHeader);
  const unsigned threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  // Rows in memory: a block of plants (~2.5 kB each). Long enough that the threads rarely
  // wait for the block's slowest plant, short enough that memory stays flat in N.
  const std::size_t block = o.block_plants ? o.block_plants : 64 * static_cast<std::size_t>(threads);
  Progress progress(end - first, o.progress);
  for (std::size_t b = first; b < end; b += block) {
    const std::size_t n = std::min(block, end - b);
    std::vector<PlantRows> rows(n);
    ParallelFor(n, threads, [&](std::size_t i) {
      try {
        rows[i] = RunPlant(spec, b + i);
      } catch (const std::exception& e) {  // a thread must not throw; the error ends the sweep below
        rows[i].error = fmt::format("plant {}: {}", b + i, e.what());
      }
    });
    for (const PlantRows& r : rows) {
      if (!r.error.empty()) throw std::runtime_error(r.error);
      plants.Write(r.plants);  // throws the first failed write (a full disk), naming the file
      runs.Write(r.runs);
    }
    progress.Update(b + n - first);
  }
  plants.Flush();  // both whole before either is final
  runs.Flush();
  plants.Commit();
  runs.Commit();
  if (o.shard.count > 1)
    WriteWhole(dir / "shard.toml", fmt::format("# part of the sweep in sweep.toml: plants [{}, {})\nindex = {}\ncount = {}\n",
                                               first, end, o.shard.index, o.shard.count));
  else
    SummariseSweep(dir);
  return end - first;
}

void SummariseSweep(const fs::path& dir) {
  const reports::SweepData d = reports::ReadSweep(dir);
  reports::WriteSweepSummary(reports::Summarise(d), dir);
}

void MergeSweeps(const std::vector<fs::path>& parts, const fs::path& dir) {
  if (parts.empty()) throw std::invalid_argument("sweep-merge: no part given");
  std::string spec_text;
  std::size_t count = 0;
  std::vector<fs::path> by_index;
  for (const fs::path& p : parts) {
    if (fs::exists(dir) && fs::exists(p) && fs::equivalent(p, dir))
      throw std::invalid_argument(fmt::format("sweep-merge: --out {} is one of the parts", dir.string()));
    const SweepSpec spec = ReadSweepSpec(p);  // checks the part's own digest
    const std::string text = ReadTextFile(p / "sweep.toml");
    if (spec_text.empty()) spec_text = text;
    else if (text != spec_text)
      throw std::runtime_error(fmt::format("sweep-merge: {} is a part of another sweep (sweep.toml differs from {}'s: seed, "
                                           "plants, controllers or the ranges/config digest)",
                                           p.string(), parts.front().string()));
    if (!fs::exists(p / "shard.toml"))
      throw std::runtime_error(fmt::format("sweep-merge: {} has no shard.toml: not a part (a whole sweep, or unfinished)",
                                           p.string()));
    toml::table shard;
    try {
      shard = ParseTomlFile((p / "shard.toml").string());
    } catch (const ConfigError& e) {
      throw std::runtime_error(fmt::format("sweep-merge: {}", e.what()));
    }
    const auto index = shard["index"].value<std::int64_t>(), n = shard["count"].value<std::int64_t>();
    if (!index || !n || *index < 0 || *n <= 0 || *index >= *n)
      throw std::runtime_error(fmt::format("sweep-merge: {}: keys 'index', 'count' missing or out of range", (p / "shard.toml").string()));
    if (count == 0) count = static_cast<std::size_t>(*n), by_index.resize(count);
    if (static_cast<std::size_t>(*n) != count)
      throw std::runtime_error(fmt::format("sweep-merge: {} is shard {} of {}, the others of {}", p.string(), *index, *n, count));
    if (!by_index[static_cast<std::size_t>(*index)].empty())
      throw std::runtime_error(fmt::format("sweep-merge: shard {} given twice ({} and {})", *index,
                                           by_index[static_cast<std::size_t>(*index)].string(), p.string()));
    for (const char* f : {"plants.csv", "runs.csv"})
      if (!fs::exists(p / f)) throw std::runtime_error(fmt::format("sweep-merge: {} has no {} (unfinished?)", p.string(), f));
    const Shard part{static_cast<std::size_t>(*index), count};
    const std::size_t expected = part.end(spec.plants) - part.first(spec.plants);
    std::ifstream rows(p / "plants.csv");
    const auto lines = static_cast<std::size_t>(std::count(std::istreambuf_iterator<char>(rows), std::istreambuf_iterator<char>(), '\n'));
    if (lines != expected + 1)
      throw std::runtime_error(fmt::format("sweep-merge: {}/plants.csv has {} plants, shard {} of {} has {}", p.string(),
                                           lines - 1, *index, count, expected));
    by_index[static_cast<std::size_t>(*index)] = p;
  }
  for (std::size_t i = 0; i < count; ++i)
    if (by_index[i].empty()) throw std::runtime_error(fmt::format("sweep-merge: shard {} of {} is missing", i, count));
  const OutputLock lock(dir);
  for (const char* f : {"sweep.toml", "base.toml", "ranges.toml", "controllers.csv"}) WriteWhole(dir / f, ReadTextFile(by_index.front() / f));
  for (const char* f : {"plants.csv", "runs.csv"}) {
    WriteFileAtomically(dir / f, [&](std::ostream& os) {
      for (std::size_t i = 0; i < count; ++i) {
        std::ifstream in(by_index[i] / f);
        std::string line;
        for (bool header = true; std::getline(in, line); header = false)
          if (!header || i == 0) os << line << '\n';
      }
    });
  }
  fs::remove(dir / "shard.toml");
  SummariseSweep(dir);
}

RunResult ReplaySweepRun(const fs::path& dir, std::size_t plant, int set, const std::string& controller, bool keep_trace) {
  const SweepSpec spec = ReadSweepSpec(dir);
  if (plant >= spec.plants)
    throw std::invalid_argument(fmt::format("--plant: {} is not below the sweep's {} plants", plant, spec.plants));
  if (std::find(spec.controllers.begin(), spec.controllers.end(), controller) == spec.controllers.end())
    throw std::invalid_argument(fmt::format("--controller: '{}' was not in the sweep (it ran: {})", controller,
                                            fmt::join(spec.controllers, ", ")));
  return RunClosedLoop(SweepPlant(spec, plant), set, controller, keep_trace);
}

}  // namespace hydroarc

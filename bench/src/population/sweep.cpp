#include "hydroarc/bench/population/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/files.hpp"
#include "hydroarc/bench/core/identify.hpp"
#include "hydroarc/bench/core/integers.hpp"
#include "hydroarc/bench/core/outputs.hpp"
#include "hydroarc/bench/core/plugins.hpp"
#include "hydroarc/reports/atomic_file.hpp"
#include "hydroarc/reports/study_data.hpp"
#include "hydroarc/reports/sweep.hpp"

namespace hydroarc {

namespace {

namespace fs = std::filesystem;




std::string SpecToml(const SweepSpec& s) {
  toml::array plugins, digests;
  for (const std::string& p : s.plugins) plugins.push_back(p);
  for (const std::string& d : s.plugin_digests) digests.push_back(d);  // of the bytes loaded
  std::ostringstream plugins_toml, digests_toml;
  plugins_toml << plugins;
  digests_toml << digests;
  return fmt::format(
      "# hydroarc sweep. Replay a run: hydroarc run --sweep DIR --plant K --set S --controller C\n"
      "# base.toml is the config every plant starts from, ranges.toml what is drawn.\n"
      "seed = {}\nplants = {}\ncontrollers = [\"{}\"]\ndigest = \"{}\"\n"
      "# The build that ran it: a merge takes parts of one build only (another may differ in the last bits).\n"
      "built = \"{}\"\n"
      "# The plug-ins it loaded: a replay or a merge needs the same --plugin.\n"
      "plugins = {}\n"
      "# FNV-1a of each plug-in's file, in that order: a replay refuses another build of one.\n"
      "plugin_digests = {}\n",
      s.seed, s.plants, fmt::join(s.controllers, "\", \""), s.digest, s.built, plugins_toml.str(),
      digests_toml.str());
}

}  // namespace

// Every value of sweep.toml a replay or a merge uses, and the two files: an edit of any of them
// is caught (a replay cannot vouch for what it did not check).
std::string SweepDigest(const SweepSpec& s) {
  const std::string all = fmt::format("{}\n--\n{}\n--\n{} {} {}\n--\n{}\n--\n{}\n--\n{}", s.base_toml, s.ranges_toml,
                                      s.seed, s.plants, fmt::join(s.controllers, ","), s.built,
                                      fmt::join(s.plugins, "\n"), fmt::join(s.plugin_digests, ","));
  return Fnv1aHex(all);
}

namespace {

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
  std::string invalid;  ///< why the draw was refused (the config's check), empty for a plant that ran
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
    out.invalid = e.what();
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

// The plants whose draws the config's checks refused, counted by the key each refusal names:
// what a sweep that ran no valid plant says.
class Refusals {
 public:
  void Add(const std::string& why) {
    std::string cause = why;
    if (const auto a = why.find("key '"); a != std::string::npos)
      if (const auto b = why.find('\'', a + 5); b != std::string::npos) cause = why.substr(a + 5, b - a - 5);
    ++counts_[cause];
    if (first_.empty()) first_ = why;
  }
  std::string NoValidPlant(std::size_t plants) const {
    std::vector<std::string> causes;
    std::size_t refused = 0;
    for (const auto& [cause, n] : counts_) {
      causes.push_back(fmt::format("{} ({})", cause, n));
      refused += n;
    }
    return fmt::format("no valid plant among {}: {} refused: {}; the first: {}", plants, refused, fmt::join(causes, ", "),
                       first_);
  }

 private:
  std::map<std::string, std::size_t> counts_;
  std::string first_;
};

// What a part's shard.toml records, and a merge checks: the files it wrote and their FNV-1a.
constexpr const char* kPartFiles[] = {"sweep.toml", "base.toml", "ranges.toml", "controllers.csv", "plants.csv", "runs.csv"};

}  // namespace

const char* DefaultSweepRanges() { return ShippedConfigText("sweep_ranges.toml"); }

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
  s.built = BuildId();
  s.plugins = LoadedPlugins();
  s.plugin_digests = LoadedPluginDigests();
  s.digest = SweepDigest(s);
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
    for (const auto& e : *p) {
      s.plugins.push_back(e.value_or(std::string()));
      plugins += " --plugin " + s.plugins.back();
    }
  const toml::array* d = t["plugin_digests"].as_array();
  if (!d)
    throw ConfigError(fmt::format("{}: key 'plugin_digests': missing (a sweep of a hydroarc older than 2026-12-22: sweep "
                                  "again)", spec_path.string()));
  for (const auto& e : *d) s.plugin_digests.push_back(e.value_or(std::string()));
  if (s.plugin_digests.size() != s.plugins.size())
    throw ConfigError(fmt::format("{}: key 'plugin_digests': {} digests for {} plug-ins", spec_path.string(),
                                  s.plugin_digests.size(), s.plugins.size()));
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
  s.digest = SweepDigest(s);
  if (s.digest != *digest)
    throw ConfigError(fmt::format("{}: key 'digest': {} does not match base.toml, ranges.toml and the keys seed, "
                                  "plants, controllers, built, plugins, plugin_digests ({}): the directory was edited "
                                  "(or written by a hydroarc older than 2026-12-22: sweep again)",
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
  ApplySeed(c, seed);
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
  // A previous sweep's files go first, and a failure below (a plant's, a full disk's, no valid
  // plant) leaves nothing of this one: the AtomicFiles remove their partials, `sweep_files` every
  // file this sweep made, and the lock the directory if it made it.
  static constexpr const char* kSweepFiles[] = {"sweep.toml", "base.toml",   "ranges.toml", "controllers.csv",
                                                "plants.csv", "runs.csv",    "summary.csv", "claims.csv",
                                                "sensitivities.csv", "shard.toml"};
  struct RemovedUnlessKept {
    const fs::path& dir;
    bool keep = false;
    ~RemovedUnlessKept() {
      std::error_code ignored;
      if (!keep)
        for (const char* f : kSweepFiles) fs::remove(dir / f, ignored);
    }
  } sweep_files{dir};
  for (const char* stale : kSweepFiles) fs::remove(dir / stale);
  const std::string spec_toml = SpecToml(spec), controllers_csv = ControllersCsv(spec.controllers);
  reports::WriteTextAtomically(dir / "sweep.toml", spec_toml);
  reports::WriteTextAtomically(dir / "base.toml", spec.base_toml);
  reports::WriteTextAtomically(dir / "ranges.toml", spec.ranges_toml);
  reports::WriteTextAtomically(dir / "controllers.csv", controllers_csv);
  reports::AtomicFile plants(dir / "plants.csv"), runs(dir / "runs.csv");
  // The parts' digests, as the bytes go out: a merge refuses a file edited or cut since.
  std::uint64_t plants_digest = Fnv1a(PlantsHeader(spec)), runs_digest = Fnv1a(kRunsHeader);
  plants.Write(PlantsHeader(spec));
  runs.Write(kRunsHeader);
  const unsigned threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  // Rows in memory: a block of plants (~2.5 kB each). Long enough that the threads rarely
  // wait for the block's slowest plant, short enough that memory stays flat in N.
  const std::size_t block = o.block_plants ? o.block_plants : 64 * static_cast<std::size_t>(threads);
  Progress progress(end - first, o.progress);
  Refusals refusals;
  std::size_t valid = 0;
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
      if (r.invalid.empty()) ++valid;
      else refusals.Add(r.invalid);
      plants.Write(r.plants);  // throws the first failed write (a full disk), naming the file
      runs.Write(r.runs);
      plants_digest = Fnv1a(r.plants, plants_digest);
      runs_digest = Fnv1a(r.runs, runs_digest);
    }
    progress.Update(b + n - first);
  }
  // A whole sweep of refused draws has nothing to summarise: say why rather than "wrote N plants".
  // A part may hold none (its plants may be few); the merge checks the whole.
  if (valid == 0 && o.shard.count == 1) throw std::runtime_error(fmt::format("sweep: {}", refusals.NoValidPlant(end - first)));
  plants.Flush();  // both whole before either is final
  runs.Flush();
  plants.Commit();
  runs.Commit();
  if (o.shard.count > 1) {
    // The part's manifest, written last (a part without it is unfinished): the plants and sets
    // it holds, and the FNV-1a of each file it wrote.
    const std::string written[] = {spec_toml, spec.base_toml, spec.ranges_toml, controllers_csv};
    std::string digests;
    for (std::size_t i = 0; i < std::size(written); ++i)
      digests += fmt::format("\"{}\" = \"{}\"\n", kPartFiles[i], DigestHex(Fnv1a(written[i])));
    digests += fmt::format("\"plants.csv\" = \"{}\"\n\"runs.csv\" = \"{}\"\n", DigestHex(plants_digest), DigestHex(runs_digest));
    std::vector<int> sets;
    for (int set = 1; set <= kNumSets; ++set) sets.push_back(set);
    reports::WriteTextAtomically(dir / "shard.toml",
               fmt::format("# part of the sweep in sweep.toml: plants [{}, {}), each valid one on sets x controllers\n"
                           "index = {}\ncount = {}\nfirst = {}\nend = {}\nsets = [{}]\n"
                           "# FNV-1a of each file of the part: sweep-merge refuses one edited or cut\n[fnv1a]\n{}",
                           first, end, o.shard.index, o.shard.count, first, end, fmt::join(sets, ", "), digests));
  } else {
    SummariseSweep(dir);
  }
  sweep_files.keep = true;
  return end - first;
}

void SummariseSweep(const fs::path& dir) {
  const reports::SweepData d = reports::ReadSweep(dir);
  reports::WriteSweepSummary(reports::Summarise(d), dir);
}

namespace {

// A part's CSV read a line at a time (memory flat in the file's size), its FNV-1a taken over
// the bytes as they pass; a last line without its '\n' is a cut file.
class CsvLines {
 public:
  explicit CsvLines(const fs::path& file) : file_(file), in_(file, std::ios::binary) {
    if (!in_) throw std::runtime_error(fmt::format("sweep-merge: {}: cannot be read", file.string()));
  }
  /// The next line without its '\n'; false at the end.
  bool Next(std::string& line) {
    if (!std::getline(in_, line)) {
      if (in_.bad()) throw std::runtime_error(fmt::format("sweep-merge: {}: cannot be read", file_.string()));
      return false;
    }
    if (in_.eof())
      throw std::runtime_error(fmt::format("sweep-merge: {}: the last line has no line end: the file was cut", file_.string()));
    digest_ = Fnv1a("\n", Fnv1a(line, digest_));
    return true;
  }
  /// FNV-1a of every byte read so far; of the file, once Next returned false.
  std::uint64_t digest() const { return digest_; }

 private:
  fs::path file_;
  std::ifstream in_;
  std::uint64_t digest_ = Fnv1a("");
};

// A part checked against its own manifest (shard.toml): the bytes of every file it wrote, the
// plants of its shard in order, and the runs of each valid plant (sets x controllers, in the
// sweep's order). Returns the plants that ran; the refused draws go to `refusals`.
std::size_t CheckPart(const fs::path& p, const SweepSpec& spec, const Shard& part, const toml::table& shard,
                      Refusals& refusals) {
  const std::string manifest = (p / "shard.toml").string();
  auto refuse = [&](const std::string& why) { return std::runtime_error(fmt::format("sweep-merge: {}", why)); };
  const std::size_t first = part.first(spec.plants), end = part.end(spec.plants);
  const auto f = shard["first"].value<std::int64_t>(), e = shard["end"].value<std::int64_t>();
  if (!f || !e || *f != static_cast<std::int64_t>(first) || *e != static_cast<std::int64_t>(end))
    throw refuse(fmt::format("{}: keys 'first', 'end' missing or not plants [{}, {}) of shard {} of {}", manifest, first,
                             end, part.index, part.count));
  std::vector<std::int64_t> sets;
  if (const toml::array* a = shard["sets"].as_array())
    for (const auto& x : *a) sets.push_back(x.value_or(std::int64_t{-1}));
  std::vector<std::int64_t> all_sets;
  for (int set = 1; set <= kNumSets; ++set) all_sets.push_back(set);
  if (sets != all_sets)
    throw refuse(fmt::format("{}: key 'sets': [{}], this build runs [{}]", manifest, fmt::join(sets, ", "),
                             fmt::join(all_sets, ", ")));
  const toml::table* digests = shard["fnv1a"].as_table();
  if (!digests) throw refuse(fmt::format("{}: no [fnv1a] table of its files (a part of an older hydroarc: rerun it)", manifest));
  std::map<std::string, std::uint64_t> digest;  // of each file, as read
  for (const char* name : kPartFiles) {
    if (!fs::exists(p / name)) throw refuse(fmt::format("{} has no {} (unfinished?)", p.string(), name));
    if (std::string_view(name) != "plants.csv" && std::string_view(name) != "runs.csv")
      digest[name] = Fnv1a(ReadTextFile(p / name));  // a few kB each
  }

  // The rows first, for a precise reason; the digests then catch an edit that keeps the shape.
  const fs::path plants_file = p / "plants.csv", runs_file = p / "runs.csv";
  // Two passes over each file, memory flat in its size: its line count first (the most precise
  // reason for a part of another shard), then its rows.
  auto count_lines = [](const fs::path& file) {
    CsvLines lines(file);
    std::string ignored;
    std::size_t n = 0;
    while (lines.Next(ignored)) ++n;
    return n;
  };
  std::string header = PlantsHeader(spec), line;
  header.pop_back();
  const std::size_t plant_lines = count_lines(plants_file);
  CsvLines plants(plants_file);
  if (!plants.Next(line) || line != header)
    throw refuse(fmt::format("{}: the header is not the sweep's ({})", plants_file.string(), header));
  if (plant_lines - 1 != end - first)
    throw refuse(fmt::format("{} has {} plants, shard {} of {} has {} (plants [{}, {}))", plants_file.string(),
                             plant_lines - 1, part.index, part.count, end - first, first, end));
  const std::size_t columns = reports::SplitCsv(header).size(), identification = 2 + spec.ranges.parameters.size();
  std::vector<std::size_t> ran;
  for (std::size_t i = 0; plants.Next(line); ++i) {
    const std::size_t k = first + i;
    const std::vector<std::string> row = reports::SplitCsv(line);
    if (row.size() != columns || row[0] != fmt::format("{}", k))
      throw refuse(fmt::format("{}: line {}: expected plant {} with {} fields: {}", plants_file.string(), i + 2, k,
                               columns, line));
    if (row[identification] == "invalid") refusals.Add(row.back());
    else ran.push_back(k);
  }
  digest["plants.csv"] = plants.digest();

  const std::size_t run_lines = count_lines(runs_file);
  CsvLines runs(runs_file);
  std::string runs_header = kRunsHeader;
  runs_header.pop_back();
  if (!runs.Next(line) || line != runs_header)
    throw refuse(fmt::format("{}: the header is not the sweep's ({})", runs_file.string(), runs_header));
  const std::size_t per_plant = static_cast<std::size_t>(kNumSets) * spec.controllers.size();
  if (run_lines - 1 != ran.size() * per_plant)
    throw refuse(fmt::format("{} has {} runs, its {} valid plants x {} sets x {} controllers are {}", runs_file.string(),
                             run_lines - 1, ran.size(), kNumSets, spec.controllers.size(), ran.size() * per_plant));
  const std::size_t run_columns = reports::SplitCsv(runs_header).size();
  std::size_t n = 1;
  for (const std::size_t k : ran)
    for (int set = 1; set <= kNumSets; ++set)
      for (const std::string& c : spec.controllers) {
        runs.Next(line);  // there: counted above
        const std::vector<std::string> row = reports::SplitCsv(line);
        if (row.size() != run_columns || row[0] != fmt::format("{}", k) || row[1] != fmt::format("{}", set) || row[2] != c)
          throw refuse(fmt::format("{}: line {}: expected plant {}, set {}, controller {} with {} fields: {}",
                                   runs_file.string(), n + 1, k, set, c, run_columns, line));
        ++n;
      }
  digest["runs.csv"] = runs.digest();

  for (const char* name : kPartFiles) {
    const auto want = (*digests)[name].value<std::string>();
    const std::string got = DigestHex(digest[name]);
    if (!want) throw refuse(fmt::format("{}: key 'fnv1a.\"{}\"': missing", manifest, name));
    if (*want != got)
      throw refuse(fmt::format("{}/{}: FNV-1a {}, the part recorded {} in shard.toml: the file was changed after the "
                               "sweep wrote it",
                               p.string(), name, got, *want));
  }
  return ran.size();
}

// The ancestors of `dir` that do not exist yet, deepest first: what a refused merge removes.
std::vector<fs::path> MissingAncestors(const fs::path& dir) {
  std::vector<fs::path> missing;
  for (fs::path a = fs::absolute(dir).parent_path(); !a.empty() && !fs::exists(a); a = a.parent_path()) {
    missing.push_back(a);
    if (a == a.parent_path()) break;
  }
  return missing;
}

}  // namespace

namespace {

// Every part checked (one sweep, shard K of N once each, its files against its shard.toml)
// and the parts put in the order of their recorded shard index; refuses a merge with no
// valid plant.
std::vector<fs::path> CheckedPartsInOrder(const std::vector<fs::path>& parts, const fs::path& dir) {
  std::string spec_text;
  std::size_t count = 0, valid = 0;
  std::optional<SweepSpec> spec;
  Refusals refusals;
  std::vector<fs::path> by_index;  // the parts in the order of their recorded shard index
  for (const fs::path& p : parts) {
    if (fs::exists(dir) && fs::exists(p) && fs::equivalent(p, dir))
      throw std::invalid_argument(fmt::format("sweep-merge: --out {} is one of the parts", dir.string()));
    spec = ReadSweepSpec(p);  // checks the part's own digest
    const std::string text = ReadTextFile(p / "sweep.toml");
    if (spec_text.empty()) spec_text = text;
    else if (text != spec_text)
      throw std::runtime_error(fmt::format("sweep-merge: {} is a part of another sweep (sweep.toml differs from {}'s: seed, "
                                           "plants, controllers, plug-ins or the ranges/config digest)",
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
    if (static_cast<std::uint64_t>(*n) != parts.size())  // before any allocation by its count
      throw std::runtime_error(fmt::format("sweep-merge: {}: shard {} of {}, but {} parts given{}",
                                           (p / "shard.toml").string(), *index, *n, parts.size(),
                                           static_cast<std::uint64_t>(*n) > parts.size() ? ": a part is missing" : ""));
    if (count == 0) count = static_cast<std::size_t>(*n), by_index.resize(count);
    if (static_cast<std::size_t>(*n) != count)
      throw std::runtime_error(fmt::format("sweep-merge: {} is shard {} of {}, the others of {}", p.string(), *index, *n, count));
    if (!by_index[static_cast<std::size_t>(*index)].empty())
      throw std::runtime_error(fmt::format("sweep-merge: shard {} given twice ({} and {})", *index,
                                           by_index[static_cast<std::size_t>(*index)].string(), p.string()));
    valid += CheckPart(p, *spec, {static_cast<std::size_t>(*index), count}, shard, refusals);
    by_index[static_cast<std::size_t>(*index)] = p;
  }
  for (std::size_t i = 0; i < count; ++i)
    if (by_index[i].empty()) throw std::runtime_error(fmt::format("sweep-merge: shard {} of {} is missing", i, count));
  if (valid == 0) throw std::runtime_error(fmt::format("sweep-merge: {}", refusals.NoValidPlant(spec->plants)));
  return by_index;

}

// Built in --out/.merge.partial (the same filesystem, under the lock; a killed merge's is
// removed by the next) and moved in file by file, each rename whole, once the summary is
// written: a refusal leaves --out as it was (the lock removes it if it made it). sweep.toml
// goes first and comes back last, so a merge killed while moving leaves no sweep.toml
// beside a mix of files.
void WriteMerge(const std::vector<fs::path>& by_index, const fs::path& dir, bool dir_held) {
  const std::size_t count = by_index.size();
  const std::vector<fs::path> missing = MissingAncestors(dir);
  try {
    std::optional<OutputLock> lock;
    if (!dir_held) lock.emplace(dir);
    const fs::path tmp = dir / ".merge.partial";
    std::error_code ignored;
    fs::remove_all(tmp, ignored);
    fs::create_directory(tmp);
    try {
      for (const char* f : {"sweep.toml", "base.toml", "ranges.toml", "controllers.csv"})
        reports::WriteTextAtomically(tmp / f, ReadTextFile(by_index.front() / f));
      for (const char* f : {"plants.csv", "runs.csv"}) {
        WriteFileAtomically(tmp / f, [&](std::ostream& os) {
          for (std::size_t i = 0; i < count; ++i) {
            std::ifstream in(by_index[i] / f);
            std::string line;
            for (bool header = true; std::getline(in, line); header = false)
              if (!header || i == 0) os << line << '\n';
            if (in.bad()) throw std::runtime_error(fmt::format("sweep-merge: {}: cannot read", (by_index[i] / f).string()));
          }
        });
      }
      SummariseSweep(tmp);
      fs::remove(dir / "sweep.toml");
      fs::remove(dir / "shard.toml");  // an existing --out (hydroarc_mpi's holds the parts) keeps its other files
      std::vector<fs::path> files;  // listed first: not renamed out of a directory being read
      for (const auto& e : fs::directory_iterator(tmp))
        if (e.path().filename() != "sweep.toml") files.push_back(e.path().filename());
      for (const fs::path& f : files) fs::rename(tmp / f, dir / f);
      fs::rename(tmp / "sweep.toml", dir / "sweep.toml");
      fs::remove(tmp);
    } catch (...) {
      fs::remove_all(tmp, ignored);
      throw;
    }
  } catch (...) {
    std::error_code ignored;
    for (const fs::path& a : missing) fs::remove(a, ignored);  // only the empty ones this merge made
    throw;
  }
}

}  // namespace

void MergeSweeps(const std::vector<fs::path>& parts, const fs::path& dir, bool dir_held) {
  if (parts.empty()) throw std::invalid_argument("sweep-merge: no part given");
  if (fs::exists(dir) && !fs::is_directory(dir))
    throw std::invalid_argument(fmt::format("sweep-merge: --out {} exists and is not a directory", dir.string()));
  WriteMerge(CheckedPartsInOrder(parts, dir), dir, dir_held);
}

RunResult ReplaySweepRun(const fs::path& dir, std::size_t plant, int set, const std::string& controller, bool keep_trace) {
  const SweepSpec spec = ReadSweepSpec(dir);
  if (plant >= spec.plants)
    throw std::invalid_argument(fmt::format("--plant: {} is not below the sweep's {} plants", plant, spec.plants));
  if (std::find(spec.controllers.begin(), spec.controllers.end(), controller) == spec.controllers.end())
    throw std::invalid_argument(fmt::format("--controller: '{}' was not in the sweep (it ran: {})", controller,
                                            fmt::join(spec.controllers, ", ")));
  // Another build of a plug-in is other code under the same names: its numbers are not the
  // row's, and nothing in the replay would show it. Refused, naming both files' digests.
  const std::vector<std::string> paths = LoadedPlugins(), digests = LoadedPluginDigests();
  std::vector<std::string> loaded;
  for (std::size_t i = 0; i < paths.size(); ++i) loaded.push_back(fmt::format("{} with FNV-1a {}", paths[i], digests[i]));
  for (std::size_t i = 0; i < spec.plugin_digests.size(); ++i)
    if (std::find(digests.begin(), digests.end(), spec.plugin_digests[i]) == digests.end())
      throw ConfigError(fmt::format("{}: the sweep ran plug-in {} with FNV-1a {}; loaded here: {}: another build of a "
                                    "plug-in gives other numbers than the sweep's rows (replay with the file the sweep ran)",
                                    (dir / "sweep.toml").string(), spec.plugins[i], spec.plugin_digests[i],
                                    loaded.empty() ? "no plug-in" : fmt::format("{}", fmt::join(loaded, ", "))));
  return RunClosedLoop(SweepPlant(spec, plant), set, controller, keep_trace);
}

}  // namespace hydroarc

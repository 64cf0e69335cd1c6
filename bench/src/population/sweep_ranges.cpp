#include "hydroarc/bench/population/sweep_ranges.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/files.hpp"

namespace hydroarc {

namespace {

std::uint64_t SplitMix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

// Walks the file: a table with a `distribution` key is a parameter, any other table a level
// of the dotted key.
void Collect(const toml::table& t, const std::string& prefix, const std::string& file, std::vector<SweepParameter>& out) {
  for (const auto& [k, node] : t) {
    const std::string key = prefix + std::string(k.str());
    const toml::table* sub = node.as_table();
    if (!sub) throw ConfigError(fmt::format("{}: key '{}': expected a table (a parameter, or a level of a key)", file, key));
    if (!sub->contains("distribution")) {
      Collect(*sub, key + ".", file, out);
      continue;
    }
    auto fail = [&](const std::string& why) { return ConfigError(fmt::format("{}: key '{}': {}", file, key, why)); };
    SweepParameter p;
    p.key = key;
    for (const auto& [field, value] : *sub) {
      const std::string f(field.str());
      if (f == "distribution") {
        const auto d = value.value_exact<std::string>();
        if (!d) throw fail("'distribution' must be a string");
        if (*d == "uniform") p.distribution = Distribution::kUniform;
        else if (*d == "log-uniform") p.distribution = Distribution::kLogUniform;
        else if (*d == "normal") p.distribution = Distribution::kTruncatedNormal;
        else throw fail(fmt::format("distribution '{}' is not uniform, log-uniform or normal", *d));
      } else if (f == "source") {
        const auto s = value.value_exact<std::string>();
        if (!s) throw fail("'source' must be a string");
        p.source = *s;
      } else if (f == "min" || f == "max" || f == "mean" || f == "sd") {
        const auto v = value.value<double>();
        if (!v || !std::isfinite(*v)) throw fail(fmt::format("'{}' must be a finite number", f));
        (f == "min" ? p.min : f == "max" ? p.max : f == "mean" ? p.mean : p.sd) = *v;
      } else {
        throw fail(fmt::format("unknown field '{}' (known: distribution, min, max, mean, sd, source)", f));
      }
    }
    for (const char* need : {"min", "max"})
      if (!sub->contains(need)) throw fail(fmt::format("'{}' is missing", need));
    if (p.distribution == Distribution::kTruncatedNormal)
      for (const char* need : {"mean", "sd"})
        if (!sub->contains(need)) throw fail(fmt::format("'{}' is missing (a normal needs mean and sd)", need));
    if (p.source.empty()) throw fail("'source' is missing: say where the range comes from");
    out.push_back(p);
  }
}

// A uniform or log-uniform draw at u in [0, 1).
double DrawAt(const SweepParameter& p, double u) {
  return p.distribution == Distribution::kLogUniform ? p.min * std::pow(p.max / p.min, u) : p.min + (p.max - p.min) * u;
}
constexpr double kLargestUniform = 1.0 - 0x1.0p-53;  // PlantStream::Uniform's largest value

void Check(const SweepParameter& p, const std::string& file) {
  auto fail = [&](const std::string& why) { return ConfigError(fmt::format("{}: key '{}': {}", file, p.key, why)); };
  if (p.key.rfind("plant.", 0) != 0)
    throw fail("only plant parameters are drawn (the controllers' model and gains stay nominal, as on a fleet)");
  StudyConfig probe;
  FieldFinder finder(p.key);
  probe.visit(finder);
  if (finder.kind().empty()) throw fail("no such parameter in the config (see `hydroarc config`)");
  if (!finder.number()) throw fail(fmt::format("is {}, not a real number that can be drawn", finder.kind()));
  if (!(p.min <= p.max)) throw fail(fmt::format("inverted bounds: min {} > max {}", p.min, p.max));
  if (p.distribution == Distribution::kLogUniform && !(p.min > 0))
    throw fail(fmt::format("a log-uniform range needs min > 0 (min = {})", p.min));
  const ParamMeta& m = finder.meta();
  if (p.min < m.min || p.max > m.max || (m.min == kPositive && p.min <= 0))
    throw fail(fmt::format("[{}, {}] leaves the parameter's admissible range {}", p.min, p.max, RangeText(m)));
  // Finite bounds can still draw inf or NaN: max - min or max / min overflows (a log-uniform
  // from 5e-324 draws inf). The extreme draws are the ends of [0, 1) mapped; a truncated
  // normal returns only values inside its bounds.
  if (p.distribution != Distribution::kTruncatedNormal) {
    const double lo = DrawAt(p, 0.0), hi = DrawAt(p, kLargestUniform);
    if (!std::isfinite(lo) || !std::isfinite(hi))
      throw fail(fmt::format("[{}, {}] draws non-finite values ({}, {}: {} overflows); narrow the bounds", p.min,
                             p.max, lo, hi, p.distribution == Distribution::kLogUniform ? "max / min" : "max - min"));
  }
  if (p.distribution == Distribution::kTruncatedNormal) {
    if (!(p.sd > 0)) throw fail(fmt::format("a normal needs sd > 0 (sd = {})", p.sd));
    const double mass = NormalCdf((p.max - p.mean) / p.sd) - NormalCdf((p.min - p.mean) / p.sd);
    if (!(mass >= 0.01))
      throw fail(fmt::format("N({}, {}) has only {:.2g} of its mass in [{}, {}]: move the mean or widen the bounds",
                             p.mean, p.sd, mass, p.min, p.max));
  }
}

double Draw(const SweepParameter& p, PlantStream& s) {
  switch (p.distribution) {
    case Distribution::kUniform:
    case Distribution::kLogUniform: return DrawAt(p, s.Uniform());
    case Distribution::kTruncatedNormal:
      for (;;)  // at least 1% of the mass is inside (checked on load): ~100 tries at worst
        if (const double v = p.mean + p.sd * s.Normal(); v >= p.min && v <= p.max) return v;
  }
  return p.min;
}

}  // namespace

PlantStream::PlantStream(std::uint64_t sweep_seed, std::uint64_t plant, std::string_view what)
    : state_(Fnv1a(what, Fnv1a(std::string_view(reinterpret_cast<const char*>(&plant), sizeof plant),
                               Fnv1a(std::string_view(reinterpret_cast<const char*>(&sweep_seed), sizeof sweep_seed))))) {}

std::uint64_t PlantStream::Next() { return SplitMix(state_); }

double PlantStream::Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

double PlantStream::Normal() {
  const double u1 = 1.0 - Uniform();  // (0, 1]: log is finite
  const double u2 = Uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

int PlantNoiseSeed(std::uint64_t sweep_seed, std::uint64_t plant) {
  return static_cast<int>(PlantStream(sweep_seed, plant, "plant.sensors.seed").Next() >> 33);
}

SweepRanges ParseSweepRanges(const std::string& text, const std::string& file) {
  const toml::table t = ParseToml(text, file);
  SweepRanges r;
  r.file = file;
  Collect(t, "", file, r.parameters);
  if (r.parameters.empty()) throw ConfigError(fmt::format("{}: no parameter to draw", file));
  std::sort(r.parameters.begin(), r.parameters.end(), [](const auto& a, const auto& b) { return a.key < b.key; });
  for (const SweepParameter& p : r.parameters) Check(p, file);
  return r;
}

SweepRanges ReadSweepRanges(const std::string& path) { return ParseSweepRanges(ReadTomlText(path), path); }

StudyConfig DrawPlant(const StudyConfig& base, const SweepRanges& ranges, std::uint64_t sweep_seed, std::uint64_t plant,
                      std::vector<double>* drawn) {
  StudyConfig c = base;
  if (drawn) drawn->clear();
  for (const SweepParameter& p : ranges.parameters) {
    PlantStream stream(sweep_seed, plant, p.key);
    const double v = Draw(p, stream);
    FieldFinder finder(p.key);
    c.visit(finder);
    *finder.number() = v;
    if (drawn) drawn->push_back(v);
  }
  c.plant.sensors.seed = PlantNoiseSeed(sweep_seed, plant);
  CheckStudyConfig(c, fmt::format("plant {} of the sweep", plant));  // the same text whatever the ranges' path
  return c;
}

}  // namespace hydroarc

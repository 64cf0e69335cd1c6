#pragma once
// Declarative parameters. A parameter struct lists its fields once, in `visit(V&)`, each with
// its unit, meaning, source and admissible range. One declaration then gives parsing,
// printing, validation and the documentation table (in the manner of Drake's Serialize()).
// The plant library itself does no file I/O: the visitors that read and write TOML live in
// bench/, so this header has no dependency beyond the standard library.

#include <limits>
#include <string_view>

namespace hydroarc {

/// What a user needs to know about one number: unit, meaning, where the value comes from,
/// and the closed interval it must lie in (checked on every config load).
struct ParamMeta {
  std::string_view unit;
  std::string_view doc;
  std::string_view source;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};

/// A struct's visit(V& v) calls v(key, field, meta) for each field, and v.section(key, sub)
/// for a nested struct. Fields are double, int, bool (an effect's switch), std::string, or std::array<double, N> (the
/// seven θ of the ARC law, say), whose elements all share the meta's range; strings are
/// checked by the owner's CheckConsistency.

/// Open positive interval (0, max]: a zero value is rejected too.
inline constexpr double kPositive = std::numeric_limits<double>::min();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace hydroarc

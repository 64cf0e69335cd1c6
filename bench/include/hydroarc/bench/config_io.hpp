#pragma once
// Reading, writing and validating parameter structs (anything with `visit(V&)`) as TOML.
// Every error names the file, the key and the reason; nothing is half-applied: a config is
// read into a copy and only returned whole.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "hydroarc/common/param.hpp"

namespace hydroarc {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// FNV-1a, 64 bits: the digest of a config's text (the report's config digest) or of a
/// sweep's inputs; `h` continues an earlier digest.
inline std::uint64_t Fnv1a(std::string_view text, std::uint64_t h = 0xcbf29ce484222325ULL) {
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

/// The admissible range of a field as printed: "[0, 10]", "(0, 1e+10]", "any".
inline std::string RangeText(const ParamMeta& m) {
  if (m.min == -kInf && m.max == kInf) return "any";
  if (m.min == 0 && m.max == 0) return "see meaning";  // strings: checked by CheckConsistency
  const std::string lo = m.min == kPositive ? "(0" : m.min == -kInf ? "(-inf" : fmt::format("[{}", m.min);
  const std::string hi = m.max == kInf ? "inf)" : fmt::format("{}]", m.max);
  return lo + ", " + hi;
}

/// Checks every field against its ParamMeta range (NaN and infinities fail).
class RangeChecker {
 public:
  explicit RangeChecker(std::string prefix = {}) : prefix_(std::move(prefix)) {}
  template <class T> void section(std::string_view key, T& sub) {
    RangeChecker inner(prefix_ + std::string(key) + ".");
    sub.visit(inner);
    if (key_.empty()) key_ = inner.key_, reason_ = inner.reason_;
  }
  void operator()(std::string_view key, double& v, const ParamMeta& m) { Check(key, v, m); }
  void operator()(std::string_view key, int& v, const ParamMeta& m) { Check(key, v, m); }
  void operator()(std::string_view key, std::span<double> v, const ParamMeta& m) {
    for (std::size_t i = 0; i < v.size(); ++i) Check(fmt::format("{}[{}]", key, i), v[i], m);
  }
  void operator()(std::string_view, std::string&, const ParamMeta&) {}  // checked by CheckConsistency
  void operator()(std::string_view, bool&, const ParamMeta&) {}
  bool ok() const { return key_.empty(); }
  const std::string& key() const { return key_; }        ///< dotted path of the first bad field
  const std::string& reason() const { return reason_; }

 private:
  void Check(std::string_view key, double v, const ParamMeta& m) {
    if (!key_.empty()) return;
    if (!std::isfinite(v))
      reason_ = "value is not a finite number";
    else if (v < m.min || v > m.max)
      reason_ = fmt::format("{}{} is outside the admissible range {}{}, {}] ({})", v,
                            m.unit == "-" ? std::string() : " " + std::string(m.unit),
                            m.min == kPositive ? "(" : "[", m.min == kPositive ? 0.0 : m.min, m.max, m.doc);
    else
      return;
    key_ = prefix_ + std::string(key);
  }
  std::string prefix_;
  std::string key_, reason_;
};

/// Finds a field by its dotted key ("plant.valve.natural_frequency_Hz"): `number()` points at
/// it if it is a real number; otherwise `kind()` says what it is ("" if no such key).
class FieldFinder {
 public:
  explicit FieldFinder(std::string key, std::string prefix = {}) : key_(std::move(key)), prefix_(std::move(prefix)) {}
  template <class T> void section(std::string_view key, T& sub) {
    const std::string path = prefix_ + std::string(key) + ".";
    if (key_.compare(0, path.size(), path) != 0) return;
    FieldFinder inner(key_, path);
    sub.visit(inner);
    if (!inner.kind_.empty()) number_ = inner.number_, meta_ = inner.meta_, kind_ = inner.kind_;
  }
  void operator()(std::string_view key, double& v, const ParamMeta& m) {
    if (Is(key)) number_ = &v, meta_ = m, kind_ = "a real number";
  }
  void operator()(std::string_view key, int&, const ParamMeta&) { if (Is(key)) kind_ = "an integer"; }
  void operator()(std::string_view key, bool&, const ParamMeta&) { if (Is(key)) kind_ = "a switch (true/false)"; }
  void operator()(std::string_view key, std::string&, const ParamMeta&) { if (Is(key)) kind_ = "a string"; }
  void operator()(std::string_view key, std::span<double>, const ParamMeta&) {
    if (Is(key)) kind_ = "an array";
  }
  double* number() const { return number_; }
  const ParamMeta& meta() const { return meta_; }
  const std::string& kind() const { return kind_; }

 private:
  bool Is(std::string_view key) const { return key_ == prefix_ + std::string(key); }
  std::string key_, prefix_;
  double* number_ = nullptr;
  ParamMeta meta_;
  std::string kind_;
};

/// Overrides the fields present in a TOML table; rejects unknown keys and wrong types.
class TomlReader {
 public:
  TomlReader(const toml::table& table, std::string file, std::string prefix = {})
      : table_(table), file_(std::move(file)), prefix_(std::move(prefix)) {}

  template <class T> void section(std::string_view key, T& sub) {
    seen_.push_back(std::string(key));
    const toml::node* node = table_.get(key);
    if (!node) return;
    const toml::table* t = node->as_table();
    if (!t) Fail(key, "expected a table");
    TomlReader inner(*t, file_, prefix_ + std::string(key) + ".");
    sub.visit(inner);
    inner.RejectUnknown();
  }
  void operator()(std::string_view key, double& v, const ParamMeta&) {
    seen_.push_back(std::string(key));
    const toml::node* node = table_.get(key);
    if (!node) return;
    if (auto d = node->value_exact<double>()) v = *d;
    else if (auto i = node->value_exact<int64_t>()) v = static_cast<double>(*i);
    else Fail(key, "expected a number");
  }
  void operator()(std::string_view key, int& v, const ParamMeta&) {
    seen_.push_back(std::string(key));
    const toml::node* node = table_.get(key);
    if (!node) return;
    auto i = node->value_exact<int64_t>();
    if (!i) Fail(key, "expected an integer");
    if (*i < std::numeric_limits<int>::min() || *i > std::numeric_limits<int>::max())
      Fail(key, "integer out of range");
    v = static_cast<int>(*i);
  }
  void operator()(std::string_view key, bool& v, const ParamMeta&) {
    seen_.push_back(std::string(key));
    const toml::node* node = table_.get(key);
    if (!node) return;
    auto b = node->value_exact<bool>();
    if (!b) Fail(key, "expected true or false");
    v = *b;
  }
  void operator()(std::string_view key, std::string& v, const ParamMeta&) {
    seen_.push_back(std::string(key));
    const toml::node* node = table_.get(key);
    if (!node) return;
    auto str = node->value_exact<std::string>();
    if (!str) Fail(key, "expected a string");
    v = *str;
  }
  void operator()(std::string_view key, std::span<double> v, const ParamMeta&) {
    seen_.push_back(std::string(key));
    const toml::node* node = table_.get(key);
    if (!node) return;
    const toml::array* a = node->as_array();
    if (!a || a->size() != v.size()) Fail(key, fmt::format("expected an array of {} numbers", v.size()));
    for (std::size_t i = 0; i < v.size(); ++i) {
      const toml::node& e = *a->get(i);
      if (auto d = e.value_exact<double>()) v[i] = *d;
      else if (auto n = e.value_exact<int64_t>()) v[i] = static_cast<double>(*n);
      else Fail(key, fmt::format("element {} is not a number", i));
    }
  }
  void RejectUnknown() const {
    for (auto&& [k, node] : table_) {
      (void)node;
      bool known = false;
      for (const auto& s : seen_) known = known || s == k.str();
      if (!known) Fail(k.str(), "unknown key");
    }
  }

 private:
  [[noreturn]] void Fail(std::string_view key, std::string_view reason) const {
    throw ConfigError(fmt::format("{}: key '{}{}': {}", file_, prefix_, key, reason));
  }
  const toml::table& table_;
  std::string file_;
  std::string prefix_;
  std::vector<std::string> seen_;
};

/// Prints the effective config as TOML, each value commented with its unit, meaning and source
/// unless `comments` is false (the values alone, e.g. for a digest that a doc edit must not move).
class TomlWriter {
 public:
  explicit TomlWriter(std::ostream& os, std::string prefix = {}, bool comments = true)
      : os_(os), prefix_(std::move(prefix)), comments_(comments) {}
  template <class T> void section(std::string_view key, T& sub) {
    const std::string name = prefix_ + std::string(key);
    os_ << "\n[" << name << "]\n";
    TomlWriter inner(os_, name + ".", comments_);
    sub.visit(inner);
  }
  void operator()(std::string_view key, double& v, const ParamMeta& m) { Line(key, Number(v), m); }
  void operator()(std::string_view key, int& v, const ParamMeta& m) { Line(key, fmt::format("{}", v), m); }
  void operator()(std::string_view key, std::string& v, const ParamMeta& m) { Line(key, "\"" + v + "\"", m); }
  void operator()(std::string_view key, bool& v, const ParamMeta& m) { Line(key, v ? "true" : "false", m); }
  void operator()(std::string_view key, std::span<double> v, const ParamMeta& m) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{}", i ? ", " : "", Number(v[i]));
    Line(key, s + "]", m);
  }

 private:
  static std::string Number(double v) {
    std::string s = fmt::format("{}", v);
    return s.find_first_of(".eEn") == std::string::npos ? s + ".0" : s;
  }
  void Line(std::string_view key, const std::string& value, const ParamMeta& m) {
    if (comments_)
      os_ << fmt::format("{:<34} # [{}] {}; {}; {}\n", fmt::format("{} = {}", key, value), m.unit, m.doc,
                         m.source, Admissible(value, m));
    else
      os_ << key << " = " << value << "\n";
  }
  static std::string Admissible(const std::string& value, const ParamMeta& m) {
    if (value == "true" || value == "false") return "true or false";
    return "range " + RangeText(m);
  }
  std::ostream& os_;
  std::string prefix_;
  bool comments_;
};

/// Prints the parameters as a markdown table (plant/README.md is made from it).
class MarkdownWriter {
 public:
  explicit MarkdownWriter(std::ostream& os, std::string prefix = {}) : os_(os), prefix_(std::move(prefix)) {}
  template <class T> void section(std::string_view key, T& sub) {
    MarkdownWriter inner(os_, prefix_ + std::string(key) + ".");
    sub.visit(inner);
  }
  void operator()(std::string_view key, double& v, const ParamMeta& m) { Row(key, fmt::format("{:.6g}", v), m); }
  void operator()(std::string_view key, int& v, const ParamMeta& m) { Row(key, fmt::format("{}", v), m); }
  void operator()(std::string_view key, std::span<double> v, const ParamMeta& m) {
    Row(key, fmt::format("{:.4g}", fmt::join(v, ", ")), m);
  }
  void operator()(std::string_view key, std::string& v, const ParamMeta& m) { Row(key, "\"" + v + "\"", m); }
  void operator()(std::string_view key, bool& v, const ParamMeta& m) { Row(key, v ? "true" : "false", m); }

 private:
  static std::string Cell(std::string_view text) {  // a '|' would end the cell
    std::string s;
    for (char c : text) s += c == '|' ? std::string("\\|") : std::string(1, c);
    return s;
  }
  void Row(std::string_view key, const std::string& value, const ParamMeta& m) {
    const bool flag = value == "true" || value == "false";
    os_ << fmt::format("| `{}{}` | {} | {} | {} | {} | {} |\n", prefix_, key, value, Cell(m.unit),
                       Cell(flag ? "true/false" : RangeText(m)),
                       Cell(m.doc), Cell(m.source));
  }
  std::ostream& os_;
  std::string prefix_;
};

/// Parses a TOML file (or string) into `params`, starting from its current values.
template <class P> void ApplyToml(const toml::table& table, const std::string& file, P& params) {
  P copy = params;
  TomlReader reader(table, file);
  copy.visit(reader);
  reader.RejectUnknown();
  RangeChecker checker;
  copy.visit(checker);
  if (!checker.ok()) throw ConfigError(fmt::format("{}: key '{}': {}", file, checker.key(), checker.reason()));
  params = copy;
}

inline toml::table ParseTomlFile(const std::string& path) {
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) std::fclose(f);
  else throw ConfigError(fmt::format("{}: cannot open the file", path));
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ": " << e.description() << " (line " << e.source().begin.line << ", column "
       << e.source().begin.column << ")";
    throw ConfigError(os.str());
  }
}

template <class P> std::string ToToml(P params, bool comments = true) {
  std::ostringstream os;
  TomlWriter w(os, {}, comments);
  params.visit(w);
  return os.str();
}

}  // namespace hydroarc

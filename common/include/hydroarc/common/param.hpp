#pragma once
// Declarative parameters. A parameter struct lists its fields once, in `visit(V&)`, each with
// its unit, meaning, source and admissible range. One declaration then gives parsing,
// printing, validation and the documentation table (in the manner of Drake's Serialize()).
// Every library's parameter structs use it (plant, trajectories, controllers, identification);
// none of them does file I/O: the visitors that read and write TOML live in bench/, so this
// header has no dependency beyond the standard library.

#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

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
/// checked by the owner's CheckConsistency. A visitor takes arrays as std::span<double>.

/// Open positive interval (0, max]: a zero value is rejected too.
inline constexpr double kPositive = std::numeric_limits<double>::min();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- Parameters behind an interface -------------------------------------------------------
// A config holds the tables of controllers it does not know at compile time (a plug-in's). The
// visitors are templates, so a table's type is erased behind ParamVisitor: the struct's own
// template visit() runs with V = ParamVisitor, and VisitorAdapter<V> forwards each call to a
// concrete visitor. Both directions keep the struct's single visit() the only declaration.

class ParamGroup;

/// The field kinds a parameter struct may have, as virtual calls.
class ParamVisitor {
 public:
  virtual ~ParamVisitor() = default;
  virtual void operator()(std::string_view key, double& v, const ParamMeta& m) = 0;
  virtual void operator()(std::string_view key, int& v, const ParamMeta& m) = 0;
  virtual void operator()(std::string_view key, bool& v, const ParamMeta& m) = 0;
  virtual void operator()(std::string_view key, std::string& v, const ParamMeta& m) = 0;
  virtual void operator()(std::string_view key, std::span<double> v, const ParamMeta& m) = 0;
  virtual void group(std::string_view key, ParamGroup& sub) = 0;
  template <class T> void section(std::string_view key, T& sub);
};

/// A parameter struct seen through ParamVisitor; visit(V&) makes it one for any visitor.
class ParamGroup {
 public:
  virtual ~ParamGroup() = default;
  virtual void VisitErased(ParamVisitor& v) = 0;
  template <class V> void visit(V& v);
};

template <class V> class VisitorAdapter final : public ParamVisitor {
 public:
  explicit VisitorAdapter(V& v) : v_(v) {}
  void operator()(std::string_view key, double& x, const ParamMeta& m) override { v_(key, x, m); }
  void operator()(std::string_view key, int& x, const ParamMeta& m) override { v_(key, x, m); }
  void operator()(std::string_view key, bool& x, const ParamMeta& m) override { v_(key, x, m); }
  void operator()(std::string_view key, std::string& x, const ParamMeta& m) override { v_(key, x, m); }
  void operator()(std::string_view key, std::span<double> x, const ParamMeta& m) override { v_(key, x, m); }
  void group(std::string_view key, ParamGroup& sub) override { v_.section(key, sub); }

 private:
  V& v_;
};

template <class V> void ParamGroup::visit(V& v) {
  if constexpr (std::is_base_of_v<ParamVisitor, V>) {
    VisitErased(v);
  } else {
    VisitorAdapter<V> adapter(v);
    VisitErased(adapter);
  }
}

namespace detail {
template <class T> class GroupRef final : public ParamGroup {
 public:
  explicit GroupRef(T& t) : t_(t) {}
  void VisitErased(ParamVisitor& v) override { t_.visit(v); }

 private:
  T& t_;
};
}  // namespace detail

template <class T> void ParamVisitor::section(std::string_view key, T& sub) {
  if constexpr (std::is_base_of_v<ParamGroup, T>) {
    group(key, sub);
  } else {
    detail::GroupRef<T> ref(sub);
    group(key, ref);
  }
}

}  // namespace hydroarc

// The configuration mechanism shared by every module.
//
// Each module has one config struct: its defaults in the member initialisers (and nowhere else),
// a unit in a comment on every field, and one `visit(v)` that declares each field once, with its
// key and the rule its value must satisfy:
//
//   struct FooConfig {
//     static constexpr const char* kSection = "foo";
//     double leaf = 0.03;      // m, voxel edge
//     double min_depth = 0.3;  // m, nearer points are dropped
//     double max_depth = 8.0;  // m, farther points are dropped
//     int k = 10;              // points, neighbours per signature (key "neighbours")
//
//     template <class V>
//     void visit(V&& v) {
//       v("leaf", leaf, positive());
//       v("min_depth", min_depth, non_negative());
//       v("max_depth", max_depth);
//       v("neighbours", k, at_least(1), renamed_from("k"));
//     }
//     // Optional: the checks that involve more than one field.
//     void validate_relations(const RelationCheck& check) const {
//       check(max_depth > min_depth, "max_depth", max_depth,
//             "> " + check.ref("min_depth", min_depth));
//     }
//   };
//
// Rules: intervals (`positive()`, `non_negative()`, `greater_than(x)`, `at_least(x)`,
// `less_than(x)`, `at_most(x)`, `between(lo, hi)`; `&&` intersects them, e.g.
// `greater_than(0.0) && at_most(1.0)` is (0, 1]) for doubles and ints, `one_of({...})` and
// `non_empty()` for strings, `each(rule)` for the elements of a fixed-size Eigen value or a list,
// `positive_definite()` for matrices, `satisfies(predicate, "what")` for anything else; `&&` also
// joins rules of different kinds. A double (and every element of an Eigen value or a list of
// doubles) must be finite whatever its rule. `renamed_from("old")` makes the old key an error that
// names the new one. A bad value throws ConfigError "foo/leaf: expected > 0, got -1".
//
// `Validated<FooConfig>` is a FooConfig that passed its rules and relations: making one from a
// FooConfig checks it, copying one does not. `load_config()` fills a struct from any ParamSource
// (a YAML file, the ROS parameter server), refusing unknown and renamed keys, and returns it
// validated; the constructors of the modules take a Validated config, so a config is checked
// exactly once, whether it comes from a file or is a struct passed to the constructor (the
// implicit conversion checks it). A struct of several sections (PipelineConfig) declares them in
// `visit_sections(f)`; it is valid when each section is, and `section()` hands one of them on
// without checking it again.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace signature_slam {

/// A configuration value is missing, unknown, of the wrong type or out of range.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Throws ConfigError("<field>: <what>") unless `ok`.
inline void require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw ConfigError(field + ": " + what);
}

/// A configured value as error messages print it: numbers in the fewest digits that read back
/// to the same value, strings quoted, lists and Eigen values (row by row) in brackets.
std::string config_text(double value);
std::string config_text(int value);
std::string config_text(bool value);
std::string config_text(const std::string& value);
std::string config_text(const char* value);
std::string config_text(const std::vector<double>& values);
template <class Derived>
std::string config_text(const Eigen::MatrixBase<Derived>& value) {
  std::vector<double> flat;
  for (Eigen::Index r = 0; r < value.rows(); ++r)
    for (Eigen::Index c = 0; c < value.cols(); ++c)
      flat.push_back(static_cast<double>(value(r, c)));
  return config_text(flat);
}

// ---- Rules ------------------------------------------------------------------------------------

/// Base of the rules `visit` attaches to a field. A rule has `expected()`, what it accepts, and
/// `failure(value)`: "" when it accepts the value, otherwise what was expected.
struct Rule {};

/// Accepts every value (besides the finiteness of doubles).
struct NoRule : Rule {
  template <class T>
  std::string failure(const T&) const {
    return {};
  }
  std::string expected() const { return {}; }
};

/// The numbers between two bounds, each closed or open (an infinite bound is open).
class Interval : public Rule {
 public:
  Interval(double lo, bool lo_open, double hi, bool hi_open)
      : lo_(lo), hi_(hi), lo_open_(lo_open), hi_open_(hi_open) {}

  bool contains(double x) const {
    return (lo_open_ ? x > lo_ : x >= lo_) && (hi_open_ ? x < hi_ : x <= hi_);
  }
  template <class T>
  std::string failure(const T& value) const {
    static_assert(std::is_arithmetic_v<T>, "an interval rule needs a number");
    return contains(static_cast<double>(value)) ? std::string() : expected();
  }
  /// "> 0", "<= 1", "in (0, 1]".
  std::string expected() const;

  /// The intersection of two intervals.
  friend Interval operator&&(const Interval& a, const Interval& b);

 private:
  double lo_, hi_;
  bool lo_open_, hi_open_;
};

constexpr double kUnbounded = std::numeric_limits<double>::infinity();
inline Interval greater_than(double x) {
  return Interval(x, true, kUnbounded, true);
}
inline Interval at_least(double x) {
  return Interval(x, false, kUnbounded, true);
}
inline Interval less_than(double x) {
  return Interval(-kUnbounded, true, x, true);
}
inline Interval at_most(double x) {
  return Interval(-kUnbounded, true, x, false);
}
inline Interval between(double lo, double hi) {
  return Interval(lo, false, hi, false);
}
inline Interval positive() {
  return greater_than(0.0);
}
inline Interval non_negative() {
  return at_least(0.0);
}

/// A string from a fixed list.
class OneOf : public Rule {
 public:
  explicit OneOf(std::initializer_list<const char*> names) : names_(names.begin(), names.end()) {}
  std::string failure(const std::string& value) const {
    return std::find(names_.begin(), names_.end(), value) != names_.end() ? std::string()
                                                                          : expected();
  }
  /// one of "a", "b"
  std::string expected() const;

 private:
  std::vector<std::string> names_;
};
inline OneOf one_of(std::initializer_list<const char*> names) {
  return OneOf(names);
}

struct NonEmpty : Rule {
  std::string failure(const std::string& value) const {
    return value.empty() ? expected() : std::string();
  }
  std::string expected() const { return "a non-empty string"; }
};
inline NonEmpty non_empty() {
  return {};
}

/// `rule` for every element of a fixed-size Eigen value or a list of numbers.
template <class R>
struct Each : Rule {
  R rule;
  template <class Derived>
  std::string failure(const Eigen::MatrixBase<Derived>& value) const {
    for (Eigen::Index r = 0; r < value.rows(); ++r)
      for (Eigen::Index c = 0; c < value.cols(); ++c)
        if (!rule.failure(value(r, c)).empty()) return expected();
    return {};
  }
  std::string failure(const std::vector<double>& values) const {
    for (const double x : values)
      if (!rule.failure(x).empty()) return expected();
    return {};
  }
  std::string expected() const { return "each element " + rule.expected(); }
};
template <class R>
Each<R> each(R rule) {
  return Each<R>{{}, std::move(rule)};
}

/// A symmetric (to 1e-12 relative) positive-definite matrix.
struct PositiveDefinite : Rule {
  template <class Derived>
  std::string failure(const Eigen::MatrixBase<Derived>& m) const {
    using Plain = typename Derived::PlainObject;
    const Plain a = m;
    if (!a.isApprox(a.transpose(), 1e-12)) return expected();
    const Eigen::LLT<Plain> llt(a);
    const bool ok =
        llt.info() == Eigen::Success && llt.matrixL().toDenseMatrix().diagonal().minCoeff() > 0.0;
    return ok ? std::string() : expected();
  }
  std::string expected() const { return "a symmetric positive-definite matrix"; }
};
inline PositiveDefinite positive_definite() {
  return {};
}

/// Any other condition on one value: `predicate(value)` true, described by `what`.
template <class F>
struct Satisfies : Rule {
  F predicate;
  std::string what;
  template <class T>
  std::string failure(const T& value) const {
    return predicate(value) ? std::string() : what;
  }
  std::string expected() const { return what; }
};
template <class F>
Satisfies<F> satisfies(F predicate, std::string what) {
  return Satisfies<F>{{}, std::move(predicate), std::move(what)};
}

/// Both rules; a failure names the first one that refuses the value.
template <class A, class B>
struct AllOf : Rule {
  A a;
  B b;
  template <class T>
  std::string failure(const T& value) const {
    std::string why = a.failure(value);
    return why.empty() ? b.failure(value) : why;
  }
  std::string expected() const { return a.expected() + " and " + b.expected(); }
};
template <class A, class B,
          class = std::enable_if_t<std::is_base_of_v<Rule, A> && std::is_base_of_v<Rule, B>>>
AllOf<A, B> operator&&(A a, B b) {
  return AllOf<A, B>{{}, std::move(a), std::move(b)};
}

/// The key a field had before it was renamed; `load_config` refuses it naming the new key.
struct RenamedFrom {
  const char* name = nullptr;
};
inline RenamedFrom renamed_from(const char* old_name) {
  return RenamedFrom{old_name};
}

/// What `validate_relations` uses to refuse a value: `check(ok, name, given, expected)` throws
/// ConfigError "<section>/<name>: expected <expected>, got <given>" unless `ok`.
class RelationCheck {
 public:
  explicit RelationCheck(std::string section) : section_(std::move(section)) {}
  /// "<section>/<name>".
  std::string key(const char* name) const { return section_ + "/" + name; }
  /// "<section>/<name> (<value>)", to name the other field in `expected`.
  template <class T>
  std::string ref(const char* name, const T& value) const {
    return key(name) + " (" + config_text(value) + ")";
  }
  template <class T>
  void operator()(bool ok, const char* name, const T& given, const std::string& expected) const {
    if (!ok)
      throw ConfigError(key(name) + ": expected " + expected + ", got " + config_text(given));
  }

 private:
  std::string section_;
};

/// Where parameter values come from. Keys are "section/name" (e.g. "features/leaf").
/// Each `read` returns false when the key is absent and throws ConfigError when it is present
/// but has the wrong type.
class ParamSource {
 public:
  virtual ~ParamSource() = default;
  /// Names (without the section prefix) present under `section`.
  virtual std::vector<std::string> keys(const std::string& section) const = 0;
  virtual bool read(const std::string& key, double& value) const = 0;
  virtual bool read(const std::string& key, int& value) const = 0;
  virtual bool read(const std::string& key, bool& value) const = 0;
  virtual bool read(const std::string& key, std::string& value) const = 0;
  virtual bool read(const std::string& key, std::vector<double>& value) const = 0;
};

namespace detail {

// The three forms of a field declaration: v(name, field), v(name, field, rule or renamed_from),
// v(name, field, rule, renamed_from). Visitors implement field(name, value, rule, renamed).
template <class Derived>
struct FieldVisitor {
  template <class T>
  void operator()(const char* name, T& value) {
    self().field(name, value, NoRule{}, RenamedFrom{});
  }
  template <class T, class R>
  void operator()(const char* name, T& value, const R& rule) {
    if constexpr (std::is_same_v<R, RenamedFrom>) {
      self().field(name, value, NoRule{}, rule);
    } else {
      static_assert(std::is_base_of_v<Rule, R>, "the third argument of v() is a rule");
      self().field(name, value, rule, RenamedFrom{});
    }
  }
  template <class T, class R>
  void operator()(const char* name, T& value, const R& rule, RenamedFrom renamed) {
    static_assert(std::is_base_of_v<Rule, R>, "the third argument of v() is a rule");
    self().field(name, value, rule, renamed);
  }
  Derived& self() { return static_cast<Derived&>(*this); }
};

struct Key {
  std::string name;
  std::string renamed_from;  // "" when never renamed
};

struct KeyCollector : FieldVisitor<KeyCollector> {
  std::vector<Key> keys;
  template <class T, class R>
  void field(const char* name, T&, const R&, RenamedFrom renamed) {
    keys.push_back(Key{name, renamed.name != nullptr ? renamed.name : ""});
  }
};

struct SourceReader : FieldVisitor<SourceReader> {
  const ParamSource& source;
  std::string section;

  SourceReader(const ParamSource& s, std::string sec) : source(s), section(std::move(sec)) {}

  template <class T, class R>
  void field(const char* name, T& value, const R&, RenamedFrom) {
    source.read(section + "/" + name, value);
  }

  // Fixed-size Eigen vectors and matrices are read as flat lists, row by row.
  template <class Scalar, int Rows, int Cols, int O, int MR, int MC, class R>
  void field(const char* name, Eigen::Matrix<Scalar, Rows, Cols, O, MR, MC>& value, const R&,
             RenamedFrom) {
    static_assert(Rows > 0 && Cols > 0, "only fixed-size Eigen types are configurable");
    const std::string key = section + "/" + name;
    std::vector<double> flat;
    if (!source.read(key, flat)) return;
    require(
        flat.size() == static_cast<std::size_t>(Rows * Cols), key,
        "expected " + std::to_string(Rows * Cols) + " numbers, got " + std::to_string(flat.size()));
    for (int r = 0; r < Rows; ++r)
      for (int c = 0; c < Cols; ++c) value(r, c) = static_cast<Scalar>(flat[r * Cols + c]);
  }
};

template <class T, class = void>
struct HasAllFinite : std::false_type {};
template <class T>
struct HasAllFinite<T, std::void_t<decltype(std::declval<const T&>().allFinite())>>
    : std::true_type {};

// "" when every number in `value` is finite (or it holds none), otherwise what was expected.
template <class T>
std::string finiteness_failure(const T& value) {
  if constexpr (std::is_floating_point_v<T>) {
    return std::isfinite(value) ? std::string() : "a finite number";
  } else if constexpr (HasAllFinite<T>::value) {
    return value.allFinite() ? std::string() : "finite numbers";
  } else if constexpr (std::is_same_v<T, std::vector<double>>) {
    for (const double x : value)
      if (!std::isfinite(x)) return "finite numbers";
    return {};
  } else {
    return {};
  }
}

struct Checker : FieldVisitor<Checker> {
  std::string section;

  explicit Checker(std::string sec) : section(std::move(sec)) {}

  template <class T, class R>
  void field(const char* name, T& value, const R& rule, RenamedFrom) {
    if constexpr (std::is_enum_v<T>) {
      static_assert(std::is_same_v<R, NoRule>, "an enum field takes no rule: every value is valid");
    } else {
      std::string why = finiteness_failure(value);
      if (!why.empty() && !std::is_same_v<R, NoRule>) {
        why += (std::is_floating_point_v<T> ? " " : ", ") + rule.expected();
      }
      if (why.empty()) why = rule.failure(value);
      if (!why.empty()) {
        throw ConfigError(section + "/" + name + ": expected " + why + ", got " +
                          config_text(value));
      }
    }
  }
};

template <class C, class = void>
struct HasRelations : std::false_type {};
template <class C>
struct HasRelations<C, std::void_t<decltype(std::declval<const C&>().validate_relations(
                           std::declval<const RelationCheck&>()))>> : std::true_type {};

struct SectionProbe {
  template <class S>
  void operator()(S&) const {}
};
template <class C, class = void>
struct HasSections : std::false_type {};
template <class C>
struct HasSections<C, std::void_t<decltype(std::declval<C&>().visit_sections(
                          std::declval<const SectionProbe&>()))>> : std::true_type {};

// Detects a `validate()` member, which a config struct must not have: field rules live in `visit`,
// cross-field checks in `validate_relations`, and `validate()` would never be called.
template <class C, class = void>
struct HasValidate : std::false_type {};
template <class C>
struct HasValidate<C, std::void_t<decltype(std::declval<const C&>().validate())>> : std::true_type {
};

struct Trusted {};

}  // namespace detail

/// Checks every field's rule and then `validate_relations`, naming keys "<section>/<name>";
/// throws ConfigError for the first bad value.
template <class Config>
void check_config(const Config& config, const std::string& section) {
  static_assert(!detail::HasValidate<Config>::value,
                "declare each field's rule in visit() and cross-field checks in "
                "validate_relations(const RelationCheck&); validate() is not called");
  Config fields = config;  // visit() is shared with the reader, so it takes the fields mutable
  detail::Checker checker(section);
  fields.visit(checker);
  if constexpr (detail::HasRelations<Config>::value)
    config.validate_relations(RelationCheck(section));
}

/// The same under the struct's own section; a struct of sections checks each of them.
template <class Config>
void check_config(const Config& config) {
  if constexpr (detail::HasSections<Config>::value) {
    Config sections = config;
    sections.visit_sections([](auto& section) { check_config(section); });
  } else {
    check_config(config, Config::kSection);
  }
}

/// A config that passed check_config. Made from a plain config it checks it (ConfigError naming
/// the key); copies are not checked again.
template <class Config>
class Validated {
 public:
  // Implicit on purpose: a constructor taking Validated<C> accepts a plain C and checks it.
  Validated(Config config) : config_(std::move(config)) {  // NOLINT(google-explicit-constructor)
    check_config(config_);
  }

  const Config& get() const { return config_; }
  const Config& operator*() const { return config_; }
  const Config* operator->() const { return &config_; }
  operator const Config&() const { return config_; }  // NOLINT(google-explicit-constructor)

  /// One section of a validated struct of sections, already checked with it.
  template <class Section>
  Validated<Section> section(Section Config::*member) const {
    static_assert(detail::HasSections<Config>::value, "section() needs a struct of sections");
    return Validated<Section>(config_.*member, detail::Trusted{});
  }

 private:
  template <class>
  friend class Validated;
  Validated(Config config, detail::Trusted) : config_(std::move(config)) {}

  Config config_;
};

/// The parameter names of a config struct, in declaration order.
template <class Config>
std::vector<std::string> field_names(Config cfg) {
  detail::KeyCollector collector;
  cfg.visit(collector);
  std::vector<std::string> names;
  for (const detail::Key& key : collector.keys) names.push_back(key.name);
  return names;
}

/// The section names of a struct of sections, in declaration order.
template <class Config>
std::vector<std::string> section_names() {
  std::vector<std::string> names;
  Config sections;
  sections.visit_sections(
      [&](auto& section) { names.emplace_back(std::decay_t<decltype(section)>::kSection); });
  return names;
}

/// Fills `cfg` from `source` under `Config::kSection` (every section of a struct of sections),
/// keeping the values of absent keys. Throws ConfigError for an unknown key, a renamed key
/// (naming the new one) or a value of the wrong type; does not check the values.
template <class Config>
void fill_config(const ParamSource& source, Config& cfg) {
  if constexpr (detail::HasSections<Config>::value) {
    cfg.visit_sections([&](auto& section) { fill_config(source, section); });
  } else {
    const std::string section = Config::kSection;
    detail::KeyCollector collector;
    cfg.visit(collector);
    for (const std::string& key : source.keys(section)) {
      const auto& keys = collector.keys;
      if (std::any_of(keys.begin(), keys.end(), [&](const auto& k) { return k.name == key; }))
        continue;
      const auto old = std::find_if(keys.begin(), keys.end(),
                                    [&](const auto& k) { return k.renamed_from == key; });
      if (old != keys.end())
        throw ConfigError(section + "/" + key + ": renamed to " + section + "/" + old->name);
      throw ConfigError(section + "/" + key + ": unknown parameter");
    }
    detail::SourceReader reader(source, section);
    cfg.visit(reader);
  }
}

/// The defaults of `Config` filled from `source` (fill_config) and checked once (check_config).
template <class Config>
[[nodiscard]] Validated<Config> load_config(const ParamSource& source) {
  Config config;
  fill_config(source, config);
  return Validated<Config>(std::move(config));
}

}  // namespace signature_slam

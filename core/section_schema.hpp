// A scene section's keys as plain data (docs/extending.md): name, kind, accepted range or choices, and how to
// store and load the value in the section's parameter struct, held type-erased in a std::any. An interaction
// declares its section this way next to its law (physics/interaction_registry.hpp); io/ reads, checks and
// writes every such section with the same code, so a new law needs no reader code of its own.
#pragma once

#include <any>
#include <functional>
#include <type_traits>
#include <limits>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace stribeck {

using ParameterValue = std::variant<bool, long long, double, std::string>;

struct ValueRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  bool contains(double x) const { return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi); }
};
inline ValueRange any_value() { return {}; }
inline ValueRange above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false}; }
inline ValueRange at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
inline ValueRange between(double lo, bool lo_open, double hi, bool hi_open) { return {lo, hi, lo_open, hi_open}; }

enum class ParameterKind { real, integer, flag, choice };

struct ParameterKey {
  std::string key;
  ParameterKind kind = ParameterKind::real;
  ValueRange range;                  // real and integer keys
  std::vector<std::string> choices;  // choice keys, in the order messages list them
  // The value has passed the kind and range checks when store sees it; load gives what the resolved scene records.
  std::function<void(std::any&, const ParameterValue&)> store;
  std::function<ParameterValue(const std::any&)> load;
};

// How a section's rules that involve several keys talk to the reader: whether the scene gave a key, and a
// failure that names the key, its value and the rule (the reader adds the file and where the value came from).
class SectionCheck {
 public:
  virtual ~SectionCheck() = default;
  virtual bool given(const std::string& key) const = 0;
  [[noreturn]] virtual void fail(const std::string& key, const std::string& value, const std::string& rule) const = 0;
  [[noreturn]] virtual void fail(const std::string& message) const = 0;
  // The spelling of a number inside a rule's text ("must be > 0.02"), and of a value as the scene file writes it.
  virtual std::string number(double x) const = 0;
  virtual std::string value_text(double x) const = 0;
};

struct SectionSchema {
  std::string name;  // the [section] of the scene file
  std::any defaults;
  std::vector<ParameterKey> keys;
  // Rules that involve several keys and defaults derived from other keys, after every key is stored.
  std::function<void(std::any&, const SectionCheck&)> finish = [](std::any&, const SectionCheck&) {};
};

// Key makers. `access` is a member pointer or a function returning a reference to the member inside the
// parameter struct P (nested members included). Name P explicitly (real_key<P>) when the member belongs to a
// base of P: deduced from the member pointer, P would be that base, and the section holds a P.
template <class P, class Access>
ParameterKey real_key(std::string key, Access access, ValueRange range) {
  ParameterKey k;
  k.key = std::move(key);
  k.kind = ParameterKind::real;
  k.range = range;
  k.store = [access](std::any& a, const ParameterValue& v) {
    std::invoke(access, std::any_cast<P&>(a)) = std::get<double>(v);
  };
  k.load = [access](const std::any& a) {
    return ParameterValue(std::invoke(access, const_cast<P&>(std::any_cast<const P&>(a))));
  };
  return k;
}
template <class P>
ParameterKey real_key(std::string key, double P::*member, ValueRange range) {
  return real_key<P, double P::*>(std::move(key), member, range);
}

template <class P>
ParameterKey flag_key(std::string key, bool P::*member) {
  ParameterKey k;
  k.key = std::move(key);
  k.kind = ParameterKind::flag;
  k.store = [member](std::any& a, const ParameterValue& v) { std::any_cast<P&>(a).*member = std::get<bool>(v); };
  k.load = [member](const std::any& a) { return ParameterValue(std::any_cast<const P&>(a).*member); };
  return k;
}

template <class P, class I>
ParameterKey integer_key(std::string key, I P::*member, long long lo) {
  ParameterKey k;
  k.key = std::move(key);
  k.kind = ParameterKind::integer;
  k.range = at_least(static_cast<double>(lo));
  k.store = [member](std::any& a, const ParameterValue& v) {
    std::any_cast<P&>(a).*member = static_cast<I>(std::get<long long>(v));
  };
  k.load = [member](const std::any& a) {
    return ParameterValue(static_cast<long long>(std::any_cast<const P&>(a).*member));
  };
  return k;
}

template <class P, class E, class Access>
ParameterKey choice_key(std::string key, Access access, std::vector<std::pair<std::string, E>> names) {
  ParameterKey k;
  k.key = std::move(key);
  k.kind = ParameterKind::choice;
  for (const auto& n : names) k.choices.push_back(n.first);
  k.store = [access, names](std::any& a, const ParameterValue& v) {
    for (const auto& [name, e] : names)
      if (name == std::get<std::string>(v)) std::invoke(access, std::any_cast<P&>(a)) = e;
  };
  k.load = [access, names](const std::any& a) {
    const E e = std::invoke(access, const_cast<P&>(std::any_cast<const P&>(a)));
    for (const auto& [name, value] : names)
      if (value == e) return ParameterValue(name);
    return ParameterValue(std::string("?"));  // unreachable: every enumerator is listed
  };
  return k;
}

}  // namespace stribeck

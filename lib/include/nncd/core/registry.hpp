#pragma once
// The component registry: every NN backend, checker and planner is one entry
// with its name, a one-line summary, its capabilities and the schema of its
// options; CLI help, validation, `nncd list` and the tests read the entries
// (docs/DESIGN.md, "The registry"). Each kind of component has one
// Registry<Entry>, where Entry holds a ComponentInfo `info` and a factory.

#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "nncd/core/error.hpp"

namespace nncd {

/// One option of a component: what `key=value` on the command line and
/// ComponentOptions in C++ may set.
struct OptionSpec {
  enum class Type { kInt, kReal, kChoice };
  std::string key;
  Type type = Type::kReal;
  std::string summary;
  double min = -std::numeric_limits<double>::infinity();  // inclusive bounds of kInt and kReal
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;        // the bound is min < value
  std::vector<std::string> choices;  // kChoice
  std::string default_value;         // as text; empty: required
};

/// What a component is and what it accepts.
struct ComponentInfo {
  std::string name;
  std::string summary;
  /// Plain words from a small vocabulary per kind (docs/DESIGN.md), e.g.
  /// "exact", "approximate", "incremental", "solids", "needs:boxes".
  std::vector<std::string> capabilities;
  std::vector<OptionSpec> options;

  bool has(std::string_view capability) const;
  const OptionSpec* option(std::string_view key) const;
  /// "key1, key2", or "none".
  std::string option_keys() const;
};

/// Option values as given (text, as on the command line), not yet checked.
class ComponentOptions {
 public:
  ComponentOptions& set(const std::string& key, const std::string& value);
  ComponentOptions& set(const std::string& key, const char* value) { return set(key, std::string(value)); }
  ComponentOptions& set(const std::string& key, double value);
  ComponentOptions& set(const std::string& key, long long value);
  ComponentOptions& set(const std::string& key, int value) { return set(key, static_cast<long long>(value)); }
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  const std::map<std::string, std::string>& values() const { return values_; }

  /// Parses "key=value" texts (a CLI argument given several times); each
  /// malformed one is an InputError naming `argument`.
  static ComponentOptions parse(const std::vector<std::string>& assignments, std::string_view argument);

 private:
  std::map<std::string, std::string> values_;
};

/// Options checked against a component's schema: every key is known, every
/// value parses and is in range, and defaults fill the rest. Errors name the
/// component, the key and what was expected.
class ResolvedOptions {
 public:
  ResolvedOptions(const ComponentInfo& info, const ComponentOptions& given);

  long long integer(std::string_view key) const;
  double real(std::string_view key) const;
  const std::string& choice(std::string_view key) const;

 private:
  const std::string& text(std::string_view key, OptionSpec::Type type) const;
  std::string component_;
  std::map<std::string, std::pair<OptionSpec::Type, std::string>, std::less<>> values_;
};

/// One line per component ("  name  summary [key=default, ...]").
std::string help_lines(const std::vector<const ComponentInfo*>& infos);

/// The entries of one kind of component, in registration order.
template <class Entry>
class Registry {
 public:
  Registry(std::string kind, std::vector<Entry> entries) : kind_(std::move(kind)), entries_(std::move(entries)) {
    for (std::size_t i = 0; i < entries_.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (entries_[i].info.name == entries_[j].info.name)
          throw std::logic_error(kind_ + " '" + entries_[i].info.name + "' registered twice");
  }

  const std::string& kind() const { return kind_; }
  const std::vector<Entry>& entries() const { return entries_; }

  const Entry* find(std::string_view name) const {
    for (const Entry& e : entries_)
      if (e.info.name == name) return &e;
    return nullptr;
  }

  /// The entry of `name`; InputError listing the known names otherwise.
  const Entry& at(std::string_view name) const {
    if (const Entry* e = find(name)) return *e;
    throw InputError("unknown " + kind_ + " '" + std::string(name) + "' (expected one of: " + joined_names() + ")");
  }

  /// The entry whose capabilities include "default", else the first: what a
  /// caller that names none gets, declared by the entry itself.
  const Entry& default_entry() const {
    for (const Entry& e : entries_)
      if (e.info.has("default")) return e;
    if (entries_.empty()) throw std::logic_error("no " + kind_ + " registered");
    return entries_.front();
  }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const Entry& e : entries_) out.push_back(e.info.name);
    return out;
  }

  std::string joined_names(std::string_view separator = ", ") const {
    std::string out;
    for (const Entry& e : entries_) out += (out.empty() ? "" : std::string(separator)) + e.info.name;
    return out;
  }

  /// "name  summary" lines, for --help.
  std::string help() const {
    std::vector<const ComponentInfo*> infos;
    for (const Entry& e : entries_) infos.push_back(&e.info);
    return help_lines(infos);
  }

 private:
  std::string kind_;
  std::vector<Entry> entries_;
};

/// An option's range or choices as text ("integer >= 1", "one of: a, b").
std::string describe_option(const OptionSpec& option);

}  // namespace nncd

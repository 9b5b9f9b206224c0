// Option parsing and validation of the component registry (core/registry.hpp).
#include "nncd/core/registry.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "nncd/core/format.hpp"

namespace nncd {

bool ComponentInfo::has(std::string_view capability) const {
  return std::find(capabilities.begin(), capabilities.end(), capability) != capabilities.end();
}

const OptionSpec* ComponentInfo::option(std::string_view key) const {
  for (const OptionSpec& o : options)
    if (o.key == key) return &o;
  return nullptr;
}

std::string ComponentInfo::option_keys() const {
  std::string out;
  for (const OptionSpec& o : options) out += (out.empty() ? "" : ", ") + o.key;
  return out.empty() ? "none" : out;
}

ComponentOptions& ComponentOptions::set(const std::string& key, const std::string& value) {
  values_[key] = value;
  return *this;
}

ComponentOptions& ComponentOptions::set(const std::string& key, double value) { return set(key, format_number(value)); }

ComponentOptions& ComponentOptions::set(const std::string& key, long long value) {
  return set(key, std::to_string(value));
}

ComponentOptions ComponentOptions::parse(const std::vector<std::string>& assignments, std::string_view argument) {
  ComponentOptions out;
  for (const std::string& a : assignments) {
    const std::size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == a.size())
      throw InputError(std::string(argument) + ": expected key=value, got '" + a + "'");
    const std::string key = a.substr(0, eq);
    if (out.has(key)) throw InputError(std::string(argument) + ": option '" + key + "' given twice");
    out.set(key, a.substr(eq + 1));
  }
  return out;
}

namespace {

const char* type_name(OptionSpec::Type type) {
  switch (type) {
    case OptionSpec::Type::kInt:
      return "an integer";
    case OptionSpec::Type::kReal:
      return "a number";
    case OptionSpec::Type::kChoice:
      return "a choice";
  }
  return "?";
}

// The whole text as a finite number, or nothing.
bool parse_real(const std::string& text, double& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

bool parse_integer(const std::string& text, long long& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end;
}

}  // namespace

std::string describe_option(const OptionSpec& o) {
  if (o.type == OptionSpec::Type::kChoice) {
    std::string out = "one of: ";
    for (std::size_t i = 0; i < o.choices.size(); ++i) out += (i ? ", " : "") + o.choices[i];
    return out;
  }
  std::string out = o.type == OptionSpec::Type::kInt ? "integer" : "number";
  const bool low = std::isfinite(o.min), high = std::isfinite(o.max);
  if (low && high && !o.min_exclusive)
    out += " in [" + format_number(o.min) + ", " + format_number(o.max) + "]";
  else if (low && high)
    out += " in (" + format_number(o.min) + ", " + format_number(o.max) + "]";
  else if (low)
    out += (o.min_exclusive ? " > " : " >= ") + format_number(o.min);
  else if (high)
    out += " <= " + format_number(o.max);
  return out;
}

ResolvedOptions::ResolvedOptions(const ComponentInfo& info, const ComponentOptions& given) : component_(info.name) {
  for (const auto& [key, text] : given.values()) {
    if (info.option(key) != nullptr) continue;
    throw InputError(info.name + ": unknown option '" + key + "' (" +
                     (info.options.empty() ? std::string("it takes none") : "expected one of: " + info.option_keys()) +
                     ")");
  }
  for (const OptionSpec& o : info.options) {
    const auto it = given.values().find(o.key);
    const bool is_given = it != given.values().end();
    const std::string text = is_given ? it->second : o.default_value;
    if (text.empty()) throw InputError(info.name + ": option '" + o.key + "' is required (" + o.summary + ")");
    const std::string bad = info.name + ": option " + o.key + "=" + text + ": expected " + describe_option(o);
    if (o.type == OptionSpec::Type::kChoice) {
      if (std::find(o.choices.begin(), o.choices.end(), text) == o.choices.end()) throw InputError(bad);
    } else {
      double value = 0.0;
      if (o.type == OptionSpec::Type::kInt) {
        long long i = 0;
        if (!parse_integer(text, i)) throw InputError(bad);
        value = static_cast<double>(i);
      } else if (!parse_real(text, value)) {
        throw InputError(bad);
      }
      if (value < o.min || value > o.max || (o.min_exclusive && value <= o.min)) throw InputError(bad);
    }
    values_.emplace(o.key, std::make_pair(o.type, text));
  }
}

const std::string& ResolvedOptions::text(std::string_view key, OptionSpec::Type type) const {
  const auto it = values_.find(key);
  // A component reading a key it did not declare, or as another type, is a
  // bug in its entry, not bad input.
  if (it == values_.end() || it->second.first != type)
    throw std::logic_error(component_ + ": option '" + std::string(key) + "' is not declared as " + type_name(type));
  return it->second.second;
}

long long ResolvedOptions::integer(std::string_view key) const {
  long long value = 0;
  parse_integer(text(key, OptionSpec::Type::kInt), value);
  return value;
}

double ResolvedOptions::real(std::string_view key) const {
  double value = 0.0;
  parse_real(text(key, OptionSpec::Type::kReal), value);
  return value;
}

const std::string& ResolvedOptions::choice(std::string_view key) const { return text(key, OptionSpec::Type::kChoice); }

std::string help_lines(const std::vector<const ComponentInfo*>& infos) {
  std::size_t width = 0;
  for (const ComponentInfo* i : infos) width = std::max(width, i->name.size());
  std::string out;
  for (const ComponentInfo* i : infos) {
    out += "  " + i->name + std::string(width - i->name.size() + 2, ' ') + i->summary;
    if (!i->options.empty()) {
      out += " [";
      for (std::size_t k = 0; k < i->options.size(); ++k) {
        const OptionSpec& o = i->options[k];
        out += (k ? ", " : "") + o.key + "=" + (o.default_value.empty() ? "<required>" : o.default_value);
      }
      out += "]";
    }
    out += "\n";
  }
  return out;
}

}  // namespace nncd

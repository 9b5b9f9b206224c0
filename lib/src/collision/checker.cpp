#include "nncd/collision/checker.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <stdexcept>
#include <utility>

#include "nncd/core/error.hpp"

namespace nncd {

namespace {

// FCL's own spellings, in the order of the enum.
constexpr std::array<std::pair<BvKind, const char*>, 5> kBvNames = {{
    {BvKind::kOBBRSS, "OBBRSS"},
    {BvKind::kOBB, "OBB"},
    {BvKind::kRSS, "RSS"},
    {BvKind::kAABB, "AABB"},
    {BvKind::kKIOS, "kIOS"},
}};

// In the order the registry lists them: the default first.
constexpr std::array<std::pair<ClearanceFieldMode, const char*>, 3> kFieldModeNames = {{
    {ClearanceFieldMode::kLazy, "lazy"},
    {ClearanceFieldMode::kOn, "on"},
    {ClearanceFieldMode::kOff, "off"},
}};

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

}  // namespace

BvKind parse_bv_kind(const std::string& text) {
  const std::string key = lower(text);
  for (const auto& [kind, name] : kBvNames)
    if (key == lower(name)) return kind;
  std::string valid;
  for (const auto& [kind, name] : kBvNames) valid.append(valid.empty() ? "" : ", ").append(name);
  throw InputError("unknown bounding volume '" + text + "': expected one of " + valid + " (case-insensitive)");
}

std::vector<std::string> bv_kind_names() {
  std::vector<std::string> out;
  for (const auto& [kind, name] : kBvNames) out.emplace_back(name);
  return out;
}

std::string bv_kind_name(BvKind kind) {
  for (const auto& [k, name] : kBvNames)
    if (k == kind) return name;
  throw InputError("bv_kind_name: not a BvKind (" + std::to_string(static_cast<int>(kind)) + ")");
}

ClearanceFieldMode parse_clearance_field_mode(const std::string& text) {
  for (const auto& [mode, name] : kFieldModeNames)
    if (text == name) return mode;
  throw InputError("unknown clearance field mode '" + text + "': expected lazy, on or off");
}

std::vector<std::string> clearance_field_mode_names() {
  std::vector<std::string> out;
  for (const auto& [mode, name] : kFieldModeNames) out.emplace_back(name);
  return out;
}

void Checker::set_robot_margins(const double*) {
  throw std::logic_error(name() + " checker: no per-robot margins (takes_robot_margins() is false)");
}

}  // namespace nncd

// nncd list: every registered component (NN backends, checkers, planners,
// connection schemes, scenarios) with its summary, capabilities and options,
// as text or JSON; tools/study.py and tests read the JSON (docs/DESIGN.md,
// "The registry").

#include <CLI/CLI.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "nncd/collision/checker_registry.hpp"
#include "nncd/core/format.hpp"
#include "nncd/nn/factory.hpp"
#include "nncd/planner/options.hpp"
#include "nncd/planner/registry.hpp"
#include "nncd/scenario/scenario.hpp"

namespace nncd::cli {
namespace {

nlohmann::ordered_json option_json(const OptionSpec& o) {
  nlohmann::ordered_json j;
  j["key"] = o.key;
  j["type"] = o.type == OptionSpec::Type::kInt ? "int" : o.type == OptionSpec::Type::kReal ? "real" : "choice";
  j["summary"] = o.summary;
  if (std::isfinite(o.min)) j["min"] = o.min;
  if (std::isfinite(o.max)) j["max"] = o.max;
  if (o.min_exclusive) j["min_exclusive"] = true;
  if (!o.choices.empty()) j["choices"] = o.choices;
  j["default"] = o.default_value.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(o.default_value);
  if (o.type != OptionSpec::Type::kChoice) j["accepts"] = describe_option(o);
  return j;
}

nlohmann::ordered_json info_json(const ComponentInfo& info) {
  nlohmann::ordered_json j;
  j["name"] = info.name;
  j["summary"] = info.summary;
  j["capabilities"] = info.capabilities;
  j["options"] = nlohmann::ordered_json::array();
  for (const OptionSpec& o : info.options) j["options"].push_back(option_json(o));
  return j;
}

struct Kind {
  const char* key;    // the JSON key
  const char* title;  // the text heading
  std::vector<const ComponentInfo*> infos;
};

template <class Entry>
std::vector<const ComponentInfo*> infos_of(const Registry<Entry>& registry) {
  std::vector<const ComponentInfo*> out;
  for (const Entry& e : registry.entries()) out.push_back(&e.info);
  return out;
}

int run_list(bool json, std::ostream& out) {
  static const std::vector<ComponentInfo> scenarios = scenario_infos();
  std::vector<const ComponentInfo*> scenario_ptrs;
  for (const ComponentInfo& i : scenarios) scenario_ptrs.push_back(&i);
  const std::vector<Kind> kinds = {
      {"nn_backends", "NN backends (--nn, --backend; options: --nn-option key=value)", infos_of(nn_backends())},
      {"checkers", "Collision checkers (--checker)", infos_of(checkers())},
      {"planners", "Planners (--planner)", infos_of(planners())},
      {"connections", "Connection schemes (--connect)", infos_of(connections())},
      {"scenarios", "Scenarios (--scenario name:key=value,...)", scenario_ptrs},
  };
  if (json) {
    nlohmann::ordered_json j;
    for (const Kind& k : kinds) {
      j[k.key] = nlohmann::ordered_json::array();
      for (const ComponentInfo* i : k.infos) j[k.key].push_back(info_json(*i));
    }
    out << j.dump() << '\n';
    return 0;
  }
  for (const Kind& k : kinds) {
    out << k.title << ":\n";
    for (const ComponentInfo* i : k.infos) {
      out << "  " << i->name << "  " << i->summary << "\n";
      if (!i->capabilities.empty()) {
        out << "      capabilities:";
        for (const std::string& c : i->capabilities) out << ' ' << c;
        out << "\n";
      }
      for (const OptionSpec& o : i->options)
        out << "      " << o.key << '=' << (o.default_value.empty() ? "<required>" : o.default_value) << "  "
            << o.summary << " (" << describe_option(o) << ")\n";
    }
    out << "\n";
  }
  return 0;
}

}  // namespace

void add_list_command(CLI::App& parent, std::ostream& out, int& exit_code) {
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = parent.add_subcommand("list", "Every registered component: NN backends, checkers, planners, ...");
  cmd->add_flag("--json", *json, "one JSON object: {kind: [{name, summary, capabilities, options}]}");
  cmd->callback([json, &out, &exit_code] { exit_code = run_list(*json, out); });
}

}  // namespace nncd::cli

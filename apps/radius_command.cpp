// nncd radius: the unit-ball volume, r_n (Eq. 1), k_n and the Sec. 5.3
// heuristic for a space spec, as one JSON object.

#include <CLI/CLI.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "nncd/core/error.hpp"
#include "nncd/space/spec.hpp"
#include "nncd/volume/ball_volume.hpp"
#include "nncd/volume/radius.hpp"

namespace nncd::cli {
namespace {

struct RadiusArgs {
  std::string space;
  long long n = 0;
  double eta = 1.0;
  double free_measure = -1.0;
  double r = -1.0;
  bool has_free_measure = false, has_r = false;
};

void require(bool ok, const std::string& message) {
  if (!ok) throw InputError(message);
}

int run_radius(const RadiusArgs& args, std::ostream& out) {
  require(std::isfinite(args.eta) && args.eta > 0.0, "--eta: expected a positive finite number");
  require(!args.has_free_measure || (std::isfinite(args.free_measure) && args.free_measure > 0.0),
          "--free-measure: expected a positive finite number");
  require(!args.has_r || (std::isfinite(args.r) && args.r >= 0.0), "--r: expected a finite number >= 0");
  const SpaceSpec spec = parse_space_spec(args.space);
  const std::vector<Atom> atoms = spec.atoms();
  const double n = static_cast<double>(args.n);
  const ConnectionRadius radius =
      connection_radius(atoms, n, args.eta, args.has_free_measure ? args.free_measure : -1.0);

  nlohmann::ordered_json json;
  json["space"] = spec.to_string();
  json["dimension"] = radius.dimension;
  json["unit_ball_volume"] = radius.unit_ball_volume;
  json["measure"] = radius.measure;
  json["r_n"] = radius.r_n;
  json["k_n"] = k_n(radius.dimension, n);
  if (args.has_r) json["ball_volume"] = ball_volume(atoms, args.r);
  if (radius.heuristic_applies) {
    json["heuristic_r_n"] = radius.heuristic_r_n;
    json["effective_space"] = radius.effective_space;
  }
  out << json.dump() << '\n';
  return 0;
}

}  // namespace

void add_radius_command(CLI::App& parent, std::ostream& out, int& exit_code) {
  auto args = std::make_shared<RadiusArgs>();
  CLI::App* cmd = parent.add_subcommand(
      "radius", "Unit-ball volume, connection radius r_n (Eq. 1), k_n and the Sec. 5.3 heuristic for a C-space");
  cmd->add_option("--space", args->space, "C-space spec, e.g. SE3, SE2^8, R2:1xSO2:0.5xR3")->required();
  cmd->add_option("--n", args->n, "number of samples n (>= 2)")->required()->check(CLI::Range(2LL, 1000000000000LL));
  cmd->add_option("--eta", args->eta, "eta >= 1 of Eq. 1 (default 1)");
  cmd->add_option_function<double>(
      "--free-measure", [args](double v) { args->free_measure = v, args->has_free_measure = true; },
      "measure of the free space (default: the whole space: R over the unit cube, SO2 2pi, SO3 pi^2)");
  cmd->add_option_function<double>(
      "--r", [args](double v) { args->r = v, args->has_r = true; }, "also print the volume of the ball of radius R");
  cmd->callback([args, &out, &exit_code] { exit_code = run_radius(*args, out); });
}

}  // namespace nncd::cli

// nncd nn: nearest-neighbour queries over a CSV file of states, on any
// backend, with every data point as a query (excluding itself) unless
// --queries gives the query states.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <numeric>

#include "cli.hpp"
#include "nncd/core/error.hpp"
#include "nncd/core/format.hpp"
#include "nncd/io/state_csv.hpp"
#include "nncd/nn/factory.hpp"
#include "nncd/space/dispatch.hpp"

namespace nncd::cli {
namespace {

struct NnArgs {
  std::string space, backend = default_nn_backend(), data, queries, format = "csv";
  std::vector<std::string> nn_options;
  bool nearest = false;
  long long k = -1;
  double r = -1.0, all_pairs = -1.0;
};

// Output, buffered: results can be large.
class Printer {
 public:
  Printer(std::ostream& out, bool json) : out_(out), json_(json) {}
  void neighbour_header() {
    if (!json_) out_ << "query,rank,id,dist\n";
  }
  void neighbours(std::size_t query, const std::vector<Neighbor>& found) {
    if (json_) {
      nlohmann::ordered_json line;
      line["query"] = query;
      line["ids"] = nlohmann::json::array();
      line["dist"] = nlohmann::json::array();
      for (const Neighbor& n : found) {
        line["ids"].push_back(n.id);
        line["dist"].push_back(n.distance);
      }
      out_ << line.dump() << '\n';
      return;
    }
    for (std::size_t rank = 0; rank < found.size(); ++rank)
      out_ << query << ',' << rank << ',' << found[rank].id << ',' << number(found[rank].distance) << '\n';
  }
  void pair_header() {
    if (!json_) out_ << "i,j,dist\n";
  }
  void pair(const NeighborPair& p) {
    if (json_)
      out_ << "{\"i\":" << p.i << ",\"j\":" << p.j << ",\"dist\":" << number(p.distance) << "}\n";
    else
      out_ << p.i << ',' << p.j << ',' << number(p.distance) << '\n';
  }

 private:
  static std::string number(double x) { return format_number(x); }
  std::ostream& out_;
  bool json_;
};

int run_nn(const NnArgs& args, std::ostream& out) {
  const int modes = args.nearest + (args.k >= 0) + (args.r >= 0.0) + (args.all_pairs >= 0.0);
  if (modes != 1) throw InputError("give exactly one of --nearest, --k K, --r R, --all-pairs R");
  if (args.format != "csv" && args.format != "json") throw InputError("--format: expected csv or json");
  if (args.all_pairs >= 0.0 && !args.queries.empty()) throw InputError("--all-pairs takes no --queries");
  const SpaceSpec spec = parse_space_spec(args.space);
  const std::vector<Atom> atoms = spec.atoms();
  const StateStore data = read_states_csv_file(args.data, atoms);
  const bool self = args.queries.empty();
  const StateStore queries = self ? StateStore(1) : read_states_csv_file(args.queries, atoms);

  const NnBackendEntry& backend = nn_backends().at(args.backend);
  const char* query = args.nearest ? "nearest" : args.k >= 0 ? "knn" : args.r >= 0.0 ? "within" : "all_pairs";
  if (!backend.info.has(query))
    throw InputError("--backend " + args.backend + " does not answer " + query + " queries");
  const double radius = args.r >= 0.0 ? args.r : args.all_pairs;
  if (backend.info.option("radius") != nullptr && !(radius > 0.0))
    throw InputError("--backend " + args.backend + " is built for one radius: it needs --r or --all-pairs > 0");
  const ComponentOptions options =
      with_radius(args.backend, ComponentOptions::parse(args.nn_options, "--nn-option"), radius);
  return with_space(spec, [&](const auto& space) {
    std::unique_ptr<NearestNeighbors> index = make_index(args.backend, space, data, options);
    std::vector<Id> ids(data.size());
    std::iota(ids.begin(), ids.end(), Id{0});
    index->build(ids);

    Printer print(out, args.format == "json");
    if (args.all_pairs >= 0.0) {
      std::vector<NeighborPair> pairs;
      index->all_pairs_within(args.all_pairs, pairs);
      print.pair_header();
      for (const NeighborPair& p : pairs) print.pair(p);
      return 0;
    }
    const StateStore& qs = self ? data : queries;
    print.neighbour_header();
    std::vector<Neighbor> found;
    for (Id i = 0; i < qs.size(); ++i) {
      const double* q = qs[i];
      if (args.r >= 0.0) {
        index->within(q, args.r, found);
      } else {
        const std::size_t k = args.nearest ? 1 : static_cast<std::size_t>(args.k);
        index->nearest_k(q, self ? k + 1 : k, found);
      }
      if (self) {
        std::erase_if(found, [i](const Neighbor& n) { return n.id == i; });
        if (args.r < 0.0) found.resize(std::min(found.size(), args.nearest ? std::size_t{1} : std::size_t(args.k)));
      }
      print.neighbours(i, found);
    }
    return 0;
  });
}

}  // namespace

void add_nn_command(CLI::App& parent, std::ostream& out, int& exit_code) {
  auto args = std::make_shared<NnArgs>();
  CLI::App* cmd = parent.add_subcommand("nn", "Nearest neighbours of states in a CSV file, on any NN backend");
  cmd->add_option("--space", args->space, "C-space spec, e.g. SE3, SE2^8, R2:1xSO2:0.5xR3")->required();
  cmd->add_option("--backend", args->backend,
                  "NN backend (default " + default_nn_backend() + "):\n" + nn_backends().help());
  cmd->add_option("--nn-option", args->nn_options,
                  "a backend option as key=value (repeatable; the keys are in --backend's list, and `nncd list`)");
  cmd->add_option("--data", args->data, "CSV of states, one per line ('#' comments)")->required();
  cmd->add_option("--queries", args->queries, "CSV of query states (default: every data state, excluding itself)");
  cmd->add_flag("--nearest", args->nearest, "the nearest neighbour");
  cmd->add_option("--k", args->k, "the k nearest neighbours")->check(CLI::NonNegativeNumber);
  cmd->add_option("--r", args->r, "every neighbour within distance R")->check(CLI::NonNegativeNumber);
  cmd->add_option("--all-pairs", args->all_pairs, "every pair of data states within distance R")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--format", args->format, "csv (default) or json (one object per line)");
  cmd->callback([args, &out, &exit_code] { exit_code = run_nn(*args, out); });
}

}  // namespace nncd::cli

// The oracle harness (nn_oracle.hpp), compiled once for every dispatched
// space and linked by every NN test binary.

#include "nn_oracle.hpp"

#include <algorithm>

namespace nncd::test {

void expect_matches_oracle(const std::string& spec_text, const Backend& backend, OracleOptions o) {
  const SpaceSpec spec = parse_space_spec(spec_text);
  const std::vector<Atom> atoms = spec.atoms();
  with_space(spec, [&](const auto& space) {
    SCOPED_TRACE(describe(spec_text, o));
    const std::vector<double> data = hard_states(space, atoms, o.n, o.seed);
    const std::vector<double> queries = hard_queries(space, atoms, data, o.queries, o.seed + 100);
    StateStore store(space.state_size());
    for (std::size_t i = 0; i < data.size() / space.state_size(); ++i) store.add(data.data() + i * space.state_size());
    std::vector<Id> ids(store.size());
    for (Id i = 0; i < ids.size(); ++i) ids[i] = i;

    LinearIndex oracle(space, store);
    ComponentOptions options = backend.options;
    if (backend.adjust) backend.adjust(options, atoms, store.size());
    std::unique_ptr<NearestNeighbors> index = make_index(backend.name, space, store, options);
    oracle.build(ids);
    if (o.incremental) {
      for (Id id : ids) index->insert(id);
    } else {
      index->build(ids);
    }
    ASSERT_EQ(index->size(), oracle.size());

    const double r_n = o.n > 1 ? connection_radius(atoms, o.n, 1.0).r_n : 0.5;
    std::vector<double> radii = {0.0, 0.25 * r_n, r_n, 2.0 * r_n, space.extent() * 1.01};
    if (o.within_r_n) radii.resize(3);
    const std::vector<std::size_t> ks = {0, 1, 2, 7, static_cast<std::size_t>(k_n(space.dimension(), o.n + 2)),
                                         // above KBest's sorted layout (n >= 195) and below n / 2: its bound
                                         // lags between cuts, and the searches prune with it
                                         static_cast<std::size_t>(o.n) / 3, static_cast<std::size_t>(o.n),
                                         static_cast<std::size_t>(o.n) + 3};

    auto compare_all = [&](const char* phase) {
      SCOPED_TRACE(phase);
      std::vector<Neighbor> got, want;
      for (std::size_t qi = 0; qi < queries.size() / space.state_size(); ++qi) {
        const double* q = queries.data() + qi * space.state_size();
        if (index->supports(NnQuery::kNearest)) {
          const auto g = index->nearest(q), w = oracle.nearest(q);
          ASSERT_EQ(g.has_value(), w.has_value());
          if (w && o.exact) {
            EXPECT_EQ(*g, *w) << "nearest, query " << qi;
          }
        }
        if (index->supports(NnQuery::kNearestK)) {
          for (std::size_t k : ks) {
            index->nearest_k(q, k, got);
            oracle.nearest_k(q, k, want);
            if (o.exact) {
              EXPECT_EQ(got, want) << "k = " << k << ", query " << qi;
            }
          }
        }
        if (index->supports(NnQuery::kWithin)) {
          for (double r : radii) {
            index->within(q, r, got);
            oracle.within(q, r, want);
            if (o.exact) {
              EXPECT_EQ(got, want) << "r = " << r << ", query " << qi;
            } else {
              for (const Neighbor& g : got)
                EXPECT_TRUE(std::find(want.begin(), want.end(), g) != want.end()) << "false neighbour " << g.id;
            }
          }
        }
      }
      if (index->supports(NnQuery::kAllPairs)) {
        for (double r : {0.0, r_n}) {
          std::vector<NeighborPair> got_pairs, want_pairs;
          index->all_pairs_within(r, got_pairs);
          oracle.all_pairs_within(r, want_pairs);
          if (o.exact) {
            EXPECT_EQ(got_pairs, want_pairs) << "all pairs, r = " << r;
          } else {
            for (const NeighborPair& p : got_pairs)
              EXPECT_TRUE(std::binary_search(want_pairs.begin(), want_pairs.end(), p, pair_before)) << "false pair";
          }
        }
      }
    };
    compare_all("after build");

    if (o.check_remove && index->supports(NnQuery::kRemove) && o.n > 0) {
      Rng rng(o.seed + 7);
      for (int i = 0; i < o.n / 3; ++i) {
        const Id id = static_cast<Id>(rng.below(o.n));
        EXPECT_EQ(index->remove(id), oracle.remove(id)) << "remove " << id;
      }
      EXPECT_FALSE(index->remove(static_cast<Id>(o.n + 5)));
      ASSERT_EQ(index->size(), oracle.size());
      compare_all("after removals");
      for (Id id = 0; id < static_cast<Id>(o.n); id += 2) {  // put some back
        oracle.insert(id);
        index->insert(id);
      }
      ASSERT_EQ(index->size(), oracle.size());
      compare_all("after re-insertion");
    }
  });
}

}  // namespace nncd::test

// Every backend of the registry against the linear oracle on every space,
// with its default options, batch-built and grown by insertion: a backend
// registered in lib/src/nn/factory.cpp is tested here before it has tests
// of its own (docs/DESIGN.md, "Adding a component"). Exact backends must
// give the oracle's answers; approximate ones only true neighbours.

#include <gtest/gtest.h>

#include <tuple>

#include "nn_oracle.hpp"
#include "nncd/nn/factory.hpp"

namespace nncd {
namespace {

test::Backend registry_maker(const std::string& name) {
  test::Backend backend = test::backend_maker(name);
  // A backend built for one radius gets the r_n the harness queries at.
  backend.adjust = [name](ComponentOptions& o, const std::vector<Atom>& atoms, std::size_t n) {
    o = with_radius(name, o, n > 1 ? connection_radius(atoms, n, 1.0).r_n : 0.5);
  };
  return backend;
}

class EveryBackend : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(EveryBackend, MatchesTheOracle) {
  const auto& [name, spec] = GetParam();
  const ComponentInfo& info = nn_backends().at(name).info;
  const bool exact = info.has("exact"), one_radius = info.option("radius") != nullptr;
  test::expect_matches_oracle(spec, registry_maker(name),
                              {.n = 200, .seed = 11, .exact = exact, .within_r_n = one_radius});
  test::expect_matches_oracle(spec, registry_maker(name),
                              {.n = 200, .seed = 12, .incremental = true, .exact = exact, .within_r_n = one_radius});
  test::expect_matches_oracle(spec, registry_maker(name),
                              {.n = 0, .queries = 5, .seed = 13, .exact = exact, .within_r_n = one_radius});
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryBackend,
                         ::testing::Combine(::testing::ValuesIn(nn_backend_names()),
                                            ::testing::ValuesIn(test::oracle_specs())),
                         [](const auto& info) {
                           std::string name = std::get<0>(info.param) + "_" + std::get<1>(info.param);
                           for (char& c : name)
                             if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
}  // namespace nncd

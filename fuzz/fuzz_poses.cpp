// The pose reader and the checkers on arbitrary bytes, differentially: the
// first byte picks one of a few small problems, the rest is a CSV of poses
// in its layout. Every accepted pose must get the same answer from nncd's
// FCL checker as from FCL called the OMPL.app way (the peer), and the solid
// checkers must not crash on it.

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>

#include "nncd/core/error.hpp"
#include "nncd/io/state_csv.hpp"
#include "nncd/scenario/scenario.hpp"
#include "nncd/space/spec.hpp"
#include "peers/omplapp_fcl.hpp"

namespace {

struct Case {
  nncd::Problem problem;
  std::vector<nncd::Atom> atoms;
  std::unique_ptr<nncd::Checker> fcl, peer, solid;
};

std::vector<Case>& cases() {
  static std::vector<Case> all = [] {
    std::vector<Case> out;
    for (const char* spec :
         {"hypercube:d=3,mu=0.3", "grid3d:cells=2", "random_polygons:polygons=3,robots=2", "cubicles:robots=1"}) {
      Case c;
      c.problem = nncd::make_scenario(spec);
      c.atoms = nncd::parse_space_spec(c.problem.space()).atoms();
      c.fcl = c.problem.make_checker();
      if (c.problem.scene) {
        c.peer = std::make_unique<nncd::peers::OmplAppFclChecker>(*c.problem.scene);
        c.solid = c.problem.make_checker("ccd_gjk");
      }
      out.push_back(std::move(c));
    }
    return out;
  }();
  return all;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  Case& c = cases()[data[0] % cases().size()];
  std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  try {
    const nncd::StateStore poses = nncd::read_states_csv(in, c.atoms, "<fuzz>");
    for (nncd::Id i = 0; i < poses.size() && i < 64; ++i) {
      const bool ours = c.fcl->valid(poses[i]);
      if (c.peer && ours != c.peer->valid(poses[i])) std::abort();
      if (c.solid) c.solid->valid(poses[i]);
    }
  } catch (const nncd::InputError&) {
  }
  return 0;
}

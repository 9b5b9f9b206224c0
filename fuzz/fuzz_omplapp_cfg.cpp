// The OMPL.app .cfg parser on arbitrary bytes. It may reject its input with
// nncd::InputError; whatever it accepts must be a consistent problem.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "nncd/core/error.hpp"
#include "nncd/io/omplapp_cfg.hpp"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const nncd::OmplAppConfig c = nncd::parse_omplapp_cfg(in, "<fuzz>");
    check(c.dimension == 2 || c.dimension == 3);
    check(!c.robot.empty() && !c.world.empty());
    check(c.robot_line > 0 && c.world_line > 0 && c.problem_line > 0);
    check(c.section("problem") != nullptr);
    for (const nncd::OmplAppPose* p : {&c.start, &c.goal}) {
      check(p->position.allFinite() && std::isfinite(p->theta) && p->axis.allFinite());
      if (c.dimension == 2) check(p->position.z() == 0.0 && p->axis == Eigen::Vector3d::UnitZ());
      const Eigen::Quaterniond q = p->rotation();
      check(q.coeffs().allFinite() && std::abs(q.squaredNorm() - 1.0) < 1e-9);
    }
    if (c.volume)
      for (int i = 0; i < c.dimension; ++i) check(c.volume->min[i] < c.volume->max[i]);
    for (const nncd::CfgSection& s : c.sections)
      for (const nncd::CfgEntry& e : s.entries) check(!e.key.empty() && e.line > 0);
  } catch (const nncd::InputError&) {
  }
  return 0;
}

#pragma once
// The runtime space spec of the CLI and of files:
//
//   spec      := component ('x' component)*
//   component := base [':' weights] ['^' copies]
//   base      := 'R' d ['/L1' | '/L2'] | 'SO2' | 'SO3' | 'T' d | 'SE2' | 'SE3'
//   weights   := w            (every base but SE2, SE3)
//              | w1 ',' w2    (SE2, SE3: translation, rotation)
//
// Default weights are OMPL's: SE2 = R2:1 x SO2:0.5, everything else 1. White
// space between tokens is ignored. Examples: R6, SE3:1,0.5, SE2^8,
// R2:1xSO2:0.5xR3, R4/L1, T3. A bad spec throws InputError naming the
// 1-based position and what was expected there.

#include <string>
#include <string_view>
#include <vector>

#include "nncd/space/atom.hpp"

namespace nncd {

enum class SpecBase { kR, kSO2, kSO3, kTorus, kSE2, kSE3 };

struct SpecComponent {
  SpecBase base = SpecBase::kR;
  int n = 1;                    // d of R<d> and T<d>
  bool l1 = false;              // R<d>/L1
  std::vector<double> weights;  // always filled (defaults applied)
  int copies = 1;               // ^m

  /// Atoms of one copy, weights applied.
  std::vector<Atom> atoms() const;
};

struct SpaceSpec {
  std::vector<SpecComponent> components;

  /// Canonical text with every weight explicit, e.g. "SE2:1,0.5^8"; parsing
  /// it gives the same spec back.
  std::string to_string() const;

  /// Every atom of the space, copies expanded, in state order.
  std::vector<Atom> atoms() const;
};

/// Largest dimension a spec may describe; larger ones are rejected as input
/// errors rather than attempted.
inline constexpr int kMaxSpecDimension = 100000;

SpaceSpec parse_space_spec(std::string_view text);

}  // namespace nncd

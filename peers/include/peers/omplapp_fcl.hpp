#pragma once
// The peer of nncd's FCL checker: FCL called the way OMPL.app calls it,
// which is also a registered checker (collision/omplapp_fcl_checker.hpp:
// the paper's stack uses it); here under the peers' namespace, where tests,
// fuzzers and bench find their references.

#include "nncd/collision/omplapp_fcl_checker.hpp"

namespace nncd::peers {

using OmplAppFclChecker = nncd::OmplAppFclChecker;

}  // namespace nncd::peers

#pragma once
// The table of one backend's factory for every dispatched space: taking
// &make<S> instantiates the backend for S in the backend's own file, so each
// backend compiles in a translation unit of its own (docs/DESIGN.md, "The
// registry").

#include "nncd/nn/factory.hpp"

#define NNCD_INDEX_MAKERS(make) \
  ::nncd::PerSpace<::nncd::IndexMaker>::build([]<class S>() -> ::nncd::IndexMaker<S> { return &make<S>; })

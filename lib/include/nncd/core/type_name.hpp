#pragma once
// The name of a C++ class as a reader writes it, for run records that name a
// component nncd did not build (an OMPL structure or validity checker).

#include <cstdlib>
#include <memory>
#include <string>
#include <typeinfo>

#if defined(__GNUG__)
#include <cxxabi.h>
#endif

namespace nncd {

/// The demangled class name without its template arguments
/// ("ompl::NearestNeighborsGNATNoThreadSafety"); the mangled name where the
/// compiler offers no demangler.
inline std::string class_name(const std::type_info& type) {
  std::string name = type.name();
#if defined(__GNUG__)
  int status = 0;
  const std::unique_ptr<char, void (*)(void*)> demangled(abi::__cxa_demangle(type.name(), nullptr, nullptr, &status),
                                                         std::free);
  if (status == 0 && demangled) name = demangled.get();
#endif
  return name.substr(0, name.find('<'));
}

}  // namespace nncd

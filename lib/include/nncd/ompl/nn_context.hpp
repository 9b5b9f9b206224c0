#pragma once
// What an OmplNearestNeighbors learns from its scope (ompl/nearest_neighbors.hpp
// says why it must): the backend names it accepts and the one it takes, the
// SpaceInformation, and how the planner's element T yields its state.

#include <algorithm>
#include <any>
#include <cstdlib>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/datastructures/NearestNeighbors.h>

#include "nncd/core/error.hpp"
#include "nncd/nn/factory.hpp"

namespace nncd {

/// The backends OmplNearestNeighbors accepts: exact, and answering nearest,
/// k-nearest, radius, insert and remove (random_grid is neither).
inline const std::vector<std::string>& ompl_backend_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const NnBackendEntry& e : nn_backends().entries()) {
      bool all = e.info.has("exact");
      for (const char* query : {"nearest", "knn", "within", "insert", "remove"}) all = all && e.info.has(query);
      if (all) out.push_back(e.info.name);
    }
    return out;
  }();
  return names;
}

/// What a default-constructed OmplNearestNeighbors learns from its scope.
struct OmplNnContext {
  ompl::base::SpaceInformationPtr si;
  std::string backend;  // empty: NNCD_BACKEND, else default_nn_backend()
  /// Optional: a std::function<const ompl::base::State*(const T&)> for the
  /// planner's element type T (used only by an OmplNearestNeighbors<T>).
  std::any state_of;
};

/// The context the OmplNearestNeighbors constructed on this thread take, for
/// the scope's lifetime (scopes nest).
class OmplNnScope {
 public:
  explicit OmplNnScope(OmplNnContext context) : context_(std::move(context)), outer_(current_) { current_ = this; }
  ~OmplNnScope() { current_ = outer_; }
  OmplNnScope(const OmplNnScope&) = delete;
  OmplNnScope& operator=(const OmplNnScope&) = delete;

  /// The innermost scope's context, or nullptr outside every scope.
  static const OmplNnContext* current() { return current_ != nullptr ? &current_->context_ : nullptr; }

 private:
  OmplNnContext context_;
  OmplNnScope* outer_;
  static inline thread_local OmplNnScope* current_ = nullptr;
};

namespace detail {

/// The backend a context names, checked (see the header comment).
inline std::string ompl_backend_of(const std::string& given) {
  const char* env = std::getenv("NNCD_BACKEND");
  const bool from_env = given.empty() && env != nullptr && *env != '\0';
  const std::string name = !given.empty() ? given : from_env ? std::string(env) : default_nn_backend();
  const auto& names = ompl_backend_names();
  if (std::find(names.begin(), names.end(), name) != names.end()) return name;
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  throw InputError(std::string(from_env ? "NNCD_BACKEND" : "the OMPL adapter's backend") + ": unknown NN backend '" +
                   name + "' (expected one of: " + known + ")");
}

}  // namespace detail

/// How the planner's element T yields its state: the context's accessor
/// for T if it has one, else T itself (a State pointer), t->state or
/// t->getState(); empty when none applies.
template <class T>
std::function<const ompl::base::State*(const T&)> ompl_state_of(const OmplNnContext* context) {
  using StateOf = std::function<const ompl::base::State*(const T&)>;
  if (context != nullptr)
    if (const auto* given = std::any_cast<StateOf>(&context->state_of); given != nullptr && *given) return *given;
  if constexpr (std::is_convertible_v<T, const ompl::base::State*>)
    return [](const T& t) -> const ompl::base::State* { return t; };
  else if constexpr (requires(const T& t) {
                       { t->state } -> std::convertible_to<const ompl::base::State*>;
                     })
    return [](const T& t) -> const ompl::base::State* { return t->state; };
  else if constexpr (requires(const T& t) {
                       { t->getState() } -> std::convertible_to<const ompl::base::State*>;
                     })
    return [](const T& t) -> const ompl::base::State* { return t->getState(); };
  else
    return {};
}

/// The space's distance between the states of two T, as an OMPL distance
/// function; empty without a space or a way to get a T's state.
template <class T>
typename ompl::NearestNeighbors<T>::DistanceFunction ompl_space_distance(
    const ompl::base::SpaceInformationPtr& si, std::function<const ompl::base::State*(const T&)> state_of) {
  if (!si || !state_of) return {};
  return [si = si.get(), state_of = std::move(state_of)](const T& a, const T& b) {
    return si->distance(state_of(a), state_of(b));
  };
}

}  // namespace nncd

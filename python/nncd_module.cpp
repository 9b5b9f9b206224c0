// nncd._nncd: the C++ half of the Python package (python/nncd/__init__.py is
// the other). NN indexes over NumPy arrays, a problem's collision checker
// over a batch of poses, spaces (sample, distance), and the CLI in-process,
// whose JSON the Python side parses (plan, radius), so that Python gets the
// CLI's own records. Every batch call releases the GIL and loops in C++:
// one Python call per batch, never per state (docs/DESIGN.md, "Python").

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "nncd/collision/checker.hpp"
#include "nncd/core/error.hpp"
#include "nncd/core/rng.hpp"
#include "nncd/nn/factory.hpp"
#include "nncd/scenario/omplapp_problem.hpp"
#include "nncd/scenario/problem_space.hpp"
#include "nncd/scenario/scenario.hpp"
#include "nncd/space/atom.hpp"
#include "nncd/space/dispatch.hpp"
#include "nncd/space/spec.hpp"
#include "problem_args.hpp"

namespace py = pybind11;

namespace nncd::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The rows of a (n, width) array (a 1-D array of width values is one row);
// ValueError naming `what` otherwise.
std::size_t rows_of(const Array& a, int width, const char* what) {
  if (a.ndim() == 1 && a.shape(0) == width) return 1;
  if (a.ndim() != 2 || a.shape(1) != width)
    throw py::value_error(std::string(what) + ": expected an array of shape (n, " + std::to_string(width) + "), got " +
                          std::to_string(a.ndim()) + " dimension(s)" +
                          (a.ndim() >= 2 ? " with " + std::to_string(a.shape(a.ndim() - 1)) + " columns" : ""));
  return static_cast<std::size_t>(a.shape(0));
}

// A NumPy array of `rows` (x `cols`, when cols > 0) values copied from v.
template <class T>
py::array_t<T> to_array(const std::vector<T>& v, std::size_t rows, std::size_t cols) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(rows)};
  if (cols > 0) shape.push_back(static_cast<py::ssize_t>(cols));
  py::array_t<T> out(shape);
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

/// A C-space from its spec: size, sampling and distance, typed inside.
class PySpace {
 public:
  explicit PySpace(const std::string& spec) : text_(spec), spec_(parse_space_spec(spec)) {
    with_space(spec_, [&](const auto& space) {
      using S = std::decay_t<decltype(space)>;
      auto typed = std::make_shared<S>(space);
      state_size_ = typed->state_size();
      distance_ = [typed](const double* a, const double* b) { return typed->distance(a, b); };
      sample_ = [typed](Rng& rng, double* out) { typed->sample(rng, out); };
      holder_ = typed;
    });
  }

  int state_size() const { return state_size_; }
  int dimension() const { return dimension_of(spec_.atoms()); }
  const std::string& text() const { return text_; }

  py::array_t<double> sample(std::size_t n, std::uint64_t seed) const {
    std::vector<double> out(n * static_cast<std::size_t>(state_size_));
    {
      py::gil_scoped_release release;
      Rng rng(seed);
      for (std::size_t i = 0; i < n; ++i) sample_(rng, out.data() + i * state_size_);
    }
    return to_array(out, n, static_cast<std::size_t>(state_size_));
  }

  /// Row by row distances of two arrays of states (or one state against many).
  py::array_t<double> distance(const Array& a, const Array& b) const {
    const std::size_t na = rows_of(a, state_size_, "distance: a"), nb = rows_of(b, state_size_, "distance: b");
    if (na != nb && na != 1 && nb != 1)
      throw py::value_error("distance: a and b need as many rows, or one of them one row");
    const std::size_t n = std::max(na, nb);
    std::vector<double> out(n);
    const double *pa = a.data(), *pb = b.data();
    {
      py::gil_scoped_release release;
      for (std::size_t i = 0; i < n; ++i)
        out[i] = distance_(pa + (na == 1 ? 0 : i) * state_size_, pb + (nb == 1 ? 0 : i) * state_size_);
    }
    return to_array(out, n, 0);
  }

  template <class F>
  void with_typed(F&& f) const {
    with_space(spec_, [&](const auto& space) {
      using S = std::decay_t<decltype(space)>;
      f(*std::static_pointer_cast<const S>(holder_));
    });
  }

 private:
  std::string text_;
  SpaceSpec spec_;
  int state_size_ = 0;
  std::function<double(const double*, const double*)> distance_;
  std::function<void(Rng&, double*)> sample_;
  std::shared_ptr<const void> holder_;  // the typed space the functions and indexes use
};

/// An NN index of one backend over its own store of states: ids are the
/// rows in the order they were added (0, 1, ...).
class PyIndex {
 public:
  PyIndex(const std::string& spec, const std::string& backend, double radius)
      : space_(std::make_shared<PySpace>(spec)), store_(space_->state_size()) {
    // A radius of 0 is "none given": a backend built for one then says it needs it.
    const ComponentOptions options = radius > 0.0 ? with_radius(backend, {}, radius) : ComponentOptions{};
    space_->with_typed([&](const auto& space) { index_ = make_index(backend, space, store_, options); });
  }

  std::string backend() const { return index_->name(); }
  bool exact() const { return index_->exact(); }
  std::size_t size() const { return index_->size(); }
  const PySpace& space() const { return *space_; }

  py::array_t<std::int64_t> add(const Array& states) {
    const int w = space_->state_size();
    const std::size_t n = rows_of(states, w, "add");
    std::vector<std::int64_t> ids(n);
    const double* p = states.data();
    {
      py::gil_scoped_release release;
      // An empty index is built at once (a kd-tree's bulk build beats as
      // many inserts); a filled one takes the states one by one.
      const bool bulk = index_->size() == 0 && n > 1;
      std::vector<Id> added(n);
      for (std::size_t i = 0; i < n; ++i) added[i] = store_.add(p + i * w);
      if (bulk)
        index_->build(added);
      else
        for (Id id : added) index_->insert(id);
      std::copy(added.begin(), added.end(), ids.begin());
    }
    return to_array(ids, n, 0);
  }

  py::tuple nearest(const Array& queries) const {
    const int w = space_->state_size();
    const std::size_t m = rows_of(queries, w, "nearest");
    if (index_->size() == 0) throw py::value_error("nearest: the index is empty");
    std::vector<std::int64_t> ids(m);
    std::vector<double> dist(m);
    const double* q = queries.data();
    {
      py::gil_scoped_release release;
      for (std::size_t i = 0; i < m; ++i) {
        const std::optional<Neighbor> nb = index_->nearest(q + i * w);
        ids[i] = nb->id;
        dist[i] = nb->distance;
      }
    }
    return py::make_tuple(to_array(ids, m, 0), to_array(dist, m, 0));
  }

  py::tuple knn(const Array& queries, std::size_t k) const {
    const int w = space_->state_size();
    const std::size_t m = rows_of(queries, w, "knn");
    const std::size_t kk = std::min(k, index_->size());
    std::vector<std::int64_t> ids(m * kk);
    std::vector<double> dist(m * kk);
    const double* q = queries.data();
    {
      py::gil_scoped_release release;
      std::vector<Neighbor> out;
      for (std::size_t i = 0; i < m; ++i) {
        index_->nearest_k(q + i * w, k, out);
        for (std::size_t j = 0; j < kk; ++j) {
          ids[i * kk + j] = out[j].id;
          dist[i * kk + j] = out[j].distance;
        }
      }
    }
    return py::make_tuple(to_array(ids, m, kk), to_array(dist, m, kk));
  }

  /// Per query, the (ids, distances) within r, sorted; as CSR arrays
  /// (offsets of m + 1, ids, distances) that the Python side splits.
  py::tuple within(const Array& queries, double r) const {
    if (!(r >= 0)) throw py::value_error("within: the radius must be >= 0");
    const int w = space_->state_size();
    const std::size_t m = rows_of(queries, w, "within");
    std::vector<std::int64_t> offsets(m + 1, 0), ids;
    std::vector<double> dist;
    const double* q = queries.data();
    {
      py::gil_scoped_release release;
      std::vector<Neighbor> out;
      for (std::size_t i = 0; i < m; ++i) {
        index_->within(q + i * w, r, out);
        for (const Neighbor& nb : out) {
          ids.push_back(nb.id);
          dist.push_back(nb.distance);
        }
        offsets[i + 1] = static_cast<std::int64_t>(ids.size());
      }
    }
    const std::size_t total = ids.size();
    return py::make_tuple(to_array(offsets, m + 1, 0), to_array(ids, total, 0), to_array(dist, total, 0));
  }

  /// Seconds the C++ loop of nearest / knn / within takes on `queries`
  /// alone, results into one reused vector, no NumPy: the reference the
  /// binding's overhead is measured against (tools/python_overhead.py).
  double cpp_seconds(const std::string& op, const Array& queries, double arg) const {
    const int w = space_->state_size();
    const std::size_t m = rows_of(queries, w, "cpp_seconds");
    const double* q = queries.data();
    py::gil_scoped_release release;
    std::vector<Neighbor> out;
    std::size_t reported = 0;
    const auto loop = [&](auto&& one) {
      const auto t0 = std::chrono::steady_clock::now();
      for (std::size_t i = 0; i < m; ++i) {
        one(q + i * w);
        reported += out.size();
      }
      return std::chrono::steady_clock::now() - t0;
    };
    const auto elapsed = op == "nearest" ? loop([&](const double* x) { reported += index_->nearest(x)->id; })
                         : op == "knn"
                             ? loop([&](const double* x) { index_->nearest_k(x, static_cast<std::size_t>(arg), out); })
                             : loop([&](const double* x) { index_->within(x, arg, out); });
    const double s = std::chrono::duration<double>(elapsed).count();
    volatile std::size_t sink = reported;  // keep the loop
    (void)sink;
    return s;
  }

  py::tuple all_pairs(double r) const {
    if (!(r >= 0)) throw py::value_error("all_pairs: the radius must be >= 0");
    std::vector<NeighborPair> pairs;
    {
      py::gil_scoped_release release;
      index_->all_pairs_within(r, pairs);
    }
    std::vector<std::int64_t> ids(2 * pairs.size());
    std::vector<double> dist(pairs.size());
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      ids[2 * i] = pairs[i].i;
      ids[2 * i + 1] = pairs[i].j;
      dist[i] = pairs[i].distance;
    }
    return py::make_tuple(to_array(ids, pairs.size(), 2), to_array(dist, pairs.size(), 0));
  }

 private:
  std::shared_ptr<PySpace> space_;
  StateStore store_;
  std::unique_ptr<NearestNeighbors> index_;
};

// A .cfg file or a scenario spec, loaded as `nncd collide` loads it.
Problem load_problem(const std::string& problem) {
  cli::ProblemArgs args;
  const bool file = problem.size() > 4 && problem.compare(problem.size() - 4, 4, ".cfg") == 0;
  (file ? args.problem : args.scenario) = problem;
  return args.load();
}

/// Whether each pose of `poses` is valid for `problem` (a .cfg file or a
/// scenario spec) under the named checker.
py::array_t<bool> collide(const std::string& problem_name, const Array& poses, const std::string& checker_name) {
  const Problem problem = load_problem(problem_name);
  const auto checker = problem.make_checker(checker_name);
  const int w = static_cast<int>(problem.start.size());
  const std::size_t n = rows_of(poses, w, "collide: poses");
  py::array_t<bool> out(static_cast<py::ssize_t>(n));
  bool* o = out.mutable_data();
  const double* p = poses.data();
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < n; ++i) o[i] = checker->valid(p + i * w);
  }
  return out;
}

/// The CLI in-process: (exit code, stdout, stderr).
py::tuple run_cli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  int code = 0;
  {
    py::gil_scoped_release release;
    code = cli::run(args, out, err);
  }
  return py::make_tuple(code, out.str(), err.str());
}

}  // namespace
}  // namespace nncd::python

PYBIND11_MODULE(_nncd, m) {
  using namespace nncd::python;
  m.doc() = "nncd's C++ core (use the nncd package, not this module)";
  py::register_exception<nncd::InputError>(m, "InputError", PyExc_ValueError);

  py::class_<PySpace, std::shared_ptr<PySpace>>(m, "Space", "A C-space from its spec (\"SE3\", \"R2^4\", ...).")
      .def(py::init<const std::string&>(), py::arg("spec"))
      .def_property_readonly("spec", &PySpace::text, "the spec it was made from")
      .def_property_readonly("state_size", &PySpace::state_size, "doubles per state (SE3: x, y, z, qx, qy, qz, qw)")
      .def_property_readonly("dimension", &PySpace::dimension, "the manifold's dimension d (SE3: 6)")
      .def("sample", &PySpace::sample, py::arg("n"), py::arg("seed") = 1,
           "n uniform states, an (n, state_size) array; the same seed gives the same states")
      .def("distance", &PySpace::distance, py::arg("a"), py::arg("b"),
           "row-by-row distances of two arrays of states (or one state against many)");

  py::class_<PyIndex>(m, "Index")
      .def(py::init<const std::string&, const std::string&, double>(), py::arg("space"), py::arg("backend") = "kd_tree",
           py::arg("radius") = 0.0)
      .def_property_readonly("backend", &PyIndex::backend)
      .def_property_readonly("exact", &PyIndex::exact)
      .def_property_readonly("space", &PyIndex::space, py::return_value_policy::reference_internal)
      .def("__len__", &PyIndex::size)
      .def("add", &PyIndex::add, py::arg("states"))
      .def("nearest", &PyIndex::nearest, py::arg("queries"))
      .def("knn", &PyIndex::knn, py::arg("queries"), py::arg("k"))
      .def("within_csr", &PyIndex::within, py::arg("queries"), py::arg("r"))
      .def("all_pairs", &PyIndex::all_pairs, py::arg("r"))
      .def("_cpp_seconds", &PyIndex::cpp_seconds, py::arg("op"), py::arg("queries"), py::arg("arg"));

  m.def("backends", &nncd::nn_backend_names, "the NN backends' names");
  m.def("default_backend", &nncd::default_nn_backend, "the backend an Index gets when it names none");
  m.def("collide", &collide, py::arg("problem"), py::arg("poses"), py::arg("checker") = "");
  m.def("run_cli", &run_cli, py::arg("args"));
}

// C-spaces: metric axioms, geodesic interpolation, sampling, extents and
// measures, on every typed space and on its CompoundSpace twin; the seams
// (SO(2) at +-pi, the SO(3) double cover) by hand.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <type_traits>

#include "nncd/space/box_gaps.hpp"
#include "nncd/space/dispatch.hpp"
#include "space_fixtures.hpp"

namespace nncd {
namespace {

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------
// Properties every space must have, as a typed test suite.

template <class S>
struct SpaceCase;
template <>
struct SpaceCase<RealVector> {
  static RealVector make() { return RealVector(7); }
};
template <>
struct SpaceCase<RealVectorL1> {
  static RealVectorL1 make() { return RealVectorL1(5); }
};
template <>
struct SpaceCase<Euclidean<3>> {
  static Euclidean<3> make() {
    Euclidean<3> s;
    s.set_bounds({-2, -1, 0}, {2, 1, 5});
    return s;
  }
};
template <>
struct SpaceCase<SO2> {
  static SO2 make() { return SO2(); }
};
template <>
struct SpaceCase<SO3> {
  static SO3 make() { return SO3(); }
};
template <>
struct SpaceCase<SE2> {
  static SE2 make() { return make_se2(1.0, 0.5); }
};
template <>
struct SpaceCase<SE3> {
  static SE3 make() { return make_se3(2.0, 0.7); }
};
template <>
struct SpaceCase<Torus> {
  static Torus make() { return make_torus(4, 0.3); }
};
template <>
struct SpaceCase<Power<SE2>> {
  static Power<SE2> make() { return Power<SE2>(make_se2(), 8); }
};
template <>
struct SpaceCase<Power<SE3>> {
  static Power<SE3> make() { return Power<SE3>(make_se3(1.0, 0.5), 2, 1.5); }
};
template <>
struct SpaceCase<CompoundSpace> {
  static CompoundSpace make() { return CompoundSpace(parse_space_spec("R2:1xSO2:0.5xR3xSO3:0.25xR2/L1:2").atoms()); }
};

template <class S>
class SpaceProperties : public ::testing::Test {
 protected:
  S space = SpaceCase<S>::make();
  int n = 200;
  std::vector<double> states = test::sample_states(space, n, 42);
  const double* state(int i) const { return states.data() + static_cast<std::size_t>(i) * space.state_size(); }
};

using AllSpaces = ::testing::Types<RealVector, RealVectorL1, Euclidean<3>, SO2, SO3, SE2, SE3, Torus, Power<SE2>,
                                   Power<SE3>, CompoundSpace>;
TYPED_TEST_SUITE(SpaceProperties, AllSpaces);

TYPED_TEST(SpaceProperties, DistanceIsAMetric) {
  const auto& s = this->space;
  for (int i = 0; i + 2 < this->n; ++i) {
    const double* a = this->state(i);
    const double* b = this->state(i + 1);
    const double* c = this->state(i + 2);
    EXPECT_NEAR(s.distance(a, a), 0.0, 1e-7);  // acos near 1 loses half the digits
    EXPECT_EQ(s.distance(a, b), s.distance(b, a));
    EXPECT_GT(s.distance(a, b), 0.0);
    EXPECT_LE(s.distance(a, c), s.distance(a, b) + s.distance(b, c) + 1e-9);
    EXPECT_LE(s.distance(a, b), s.extent() + 1e-9);
  }
}

TYPED_TEST(SpaceProperties, DistanceWithinIsExactUpToTheBound) {
  const auto& s = this->space;
  for (int i = 0; i + 1 < this->n; ++i) {
    const double* a = this->state(i);
    const double* b = this->state(i + 1);
    const double d = s.distance(a, b);
    for (double bound : {0.0, 0.5 * d, std::nextafter(d, 0.0), d, std::nextafter(d, 1e300), 2 * d, 1e300}) {
      const double got = s.distance_within(a, b, bound);
      if (d <= bound) {
        EXPECT_EQ(got, d) << "bound " << bound;
      } else {
        EXPECT_GT(got, bound) << "d " << d;
      }
    }
  }
}

TEST(DistanceWithin, KeepsExactTiesWhenOnePartIsRoundingNoise) {
  // Same rotation, different translations: the SO(3) term is acos noise
  // (~1e-8) beside a translation of ~1; a bound equal to the distance must
  // still give the distance back.
  for (const char* text : {"SE3:1,0.3", "R3xSO3:0.1", "SE3^2", "SE2:1,0.1^3"}) {
    const SpaceSpec spec = parse_space_spec(text);
    with_space(spec, [&](const auto& s) {
      Rng rng(17);
      std::vector<double> a(s.state_size()), b(s.state_size());
      for (int trial = 0; trial < 2000; ++trial) {
        s.sample(rng, a.data());
        b = a;
        for (const Atom& atom : spec.atoms())
          if (!atom.compact())
            for (int k = 0; k < atom.dim; ++k) b[atom.offset + k] = std::round(8 * rng.uniform01()) / 8;
        const double d = s.distance(a.data(), b.data());
        EXPECT_EQ(s.distance_within(a.data(), b.data(), d), d) << text;
      }
    });
  }
}

TYPED_TEST(SpaceProperties, InterpolationIsGeodesic) {
  const auto& s = this->space;
  std::vector<double> mid(s.state_size());
  for (int i = 0; i + 1 < this->n; ++i) {
    const double* a = this->state(i);
    const double* b = this->state(i + 1);
    const double d = s.distance(a, b);
    for (double t : {0.0, 0.25, 0.5, 0.9, 1.0}) {
      s.interpolate(a, b, t, mid.data());
      EXPECT_NEAR(s.distance(a, mid.data()), t * d, 1e-6) << "t = " << t;
      EXPECT_NEAR(s.distance(mid.data(), b), (1 - t) * d, 1e-6) << "t = " << t;
    }
  }
}

TYPED_TEST(SpaceProperties, TypedAndCompoundAgree) {
  const auto& s = this->space;
  const CompoundSpace compound = CompoundSpace::of(s);
  EXPECT_EQ(compound.dimension(), s.dimension());
  EXPECT_EQ(compound.state_size(), s.state_size());
  EXPECT_NEAR(compound.extent(), s.extent(), 1e-12 * s.extent());
  EXPECT_NEAR(compound.measure(), s.measure(), 1e-12 * s.measure());
  for (int i = 0; i + 1 < this->n; ++i) {
    const double d = s.distance(this->state(i), this->state(i + 1));
    EXPECT_NEAR(compound.distance(this->state(i), this->state(i + 1)), d, 1e-12 * d);
  }
}

TYPED_TEST(SpaceProperties, SameSeedSameSamples) {
  EXPECT_EQ(test::sample_states(this->space, 50, 9), test::sample_states(this->space, 50, 9));
  EXPECT_NE(test::sample_states(this->space, 50, 9), test::sample_states(this->space, 50, 10));
}

TYPED_TEST(SpaceProperties, SamplesAreValidStates) {
  const CompoundSpace compound = CompoundSpace::of(this->space);
  for (int i = 0; i < this->n; ++i) {
    const double* x = this->state(i);
    for (const Atom& a : compound.atom_list()) {
      const double* p = x + a.offset;
      switch (a.kind) {
        case AtomKind::kEuclideanL2:
        case AtomKind::kEuclideanL1:
          for (int k = 0; k < a.dim; ++k) {
            EXPECT_GE(p[k], a.lower[k]);
            EXPECT_LT(p[k], a.upper[k]);
          }
          break;
        case AtomKind::kSO2:
          EXPECT_GE(p[0], -kPi);
          EXPECT_LT(p[0], kPi);
          break;
        case AtomKind::kSO3:
          EXPECT_NEAR(p[0] * p[0] + p[1] * p[1] + p[2] * p[2] + p[3] * p[3], 1.0, 1e-12);
          break;
      }
    }
  }
}

// ---------------------------------------------------------------------------
// Individual spaces.

TEST(Euclidean, DistancesAndBox) {
  RealVector l2(3);
  RealVectorL1 l1(3);
  const double a[] = {0, 0, 0}, b[] = {1, 2, 2};
  EXPECT_DOUBLE_EQ(l2.distance(a, b), 3.0);
  EXPECT_DOUBLE_EQ(l1.distance(a, b), 5.0);
  EXPECT_DOUBLE_EQ(l2.extent(), std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(l1.extent(), 3.0);
  l2.set_bounds({0, 0, 0}, {2, 3, 4});
  EXPECT_DOUBLE_EQ(l2.measure(), 24.0);
  EXPECT_DOUBLE_EQ(l2.extent(), std::sqrt(29.0));
  EXPECT_THROW(l2.set_bounds({0, 0, 0}, {1, 0, 1}), std::invalid_argument);
  EXPECT_THROW(l2.set_bounds({0, 0}, {1, 1}), std::invalid_argument);
  EXPECT_THROW(RealVector(0), std::invalid_argument);
}

TEST(SO2, WrapsAcrossTheSeam) {
  SO2 s;
  const double a = -kPi + 0.1, b = kPi - 0.1;
  EXPECT_NEAR(s.distance(&a, &b), 0.2, 1e-12);
  double mid;
  s.interpolate(&a, &b, 0.5, &mid);  // through the seam, not through 0
  EXPECT_NEAR(std::abs(mid), kPi, 1e-12);
  EXPECT_GE(mid, -kPi);
  EXPECT_LT(mid, kPi);
  double quarter;
  s.interpolate(&b, &a, 0.25, &quarter);
  EXPECT_NEAR(quarter, kPi - 0.05, 1e-12);
  const double zero = 0.0, antipode = -kPi;
  EXPECT_NEAR(s.distance(&zero, &antipode), kPi, 1e-15);
}

TEST(SO2, WrapAngle) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.5), 0.5);
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), -kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), -kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi + 0.25), -kPi + 0.25, 1e-12);
  EXPECT_NEAR(wrap_angle(-7 * kPi - 0.25), kPi - 0.25, 1e-12);
  for (double x = -50; x < 50; x += 0.37) {
    const double w = wrap_angle(x);
    EXPECT_GE(w, -kPi);
    EXPECT_LT(w, kPi);
    EXPECT_NEAR(std::remainder(w - x, 2 * kPi), 0.0, 1e-9);
  }
}

// Trees prune by these bounds: a box holding some states is never nearer
// than any of them, and two boxes never nearer than any pair across them.
TYPED_TEST(SpaceProperties, BoxBoundsAreLowerBounds) {
  const auto& s = this->space;
  const int size = s.state_size(), group = 5;
  auto box_of = [&](int first, std::vector<double>& lo, std::vector<double>& hi) {
    lo.assign(this->state(first), this->state(first) + size);
    hi = lo;
    for (int j = first + 1; j < first + group; ++j)
      for (int c = 0; c < size; ++c) {
        lo[c] = std::min(lo[c], this->state(j)[c]);
        hi[c] = std::max(hi[c], this->state(j)[c]);
      }
  };
  std::vector<double> lo, hi, lo2, hi2;
  int pruned = 0;
  for (int first = 0; first + 2 * group <= this->n; first += 2 * group) {
    box_of(first, lo, hi);
    box_of(first + group, lo2, hi2);
    const double between = s.box_box_lower_bound(lo.data(), hi.data(), lo2.data(), hi2.data());
    for (int i = 0; i < this->n; ++i) {
      const double bound = s.box_lower_bound(this->state(i), lo.data(), hi.data());
      pruned += bound > 0.0;
      for (int j = first; j < first + group; ++j) {
        EXPECT_LE(bound, s.distance(this->state(i), this->state(j))) << "state " << i << ", box at " << first;
        EXPECT_LE(between, s.distance(this->state(j), this->state(j + group))) << "boxes at " << first;
      }
    }
  }
  EXPECT_GT(pruned, this->n);  // the bounds are not all zero
}

// The branch-free gaps (space/box_gaps.hpp) against the scalar formulas the
// box bounds used before: for q inside, on a face, outside and at +-0 of
// boxes with lo <= hi, every squared gap and every gap added to +0 is the
// same double, so trees prune exactly as before. For every n from 1 to 17:
// the SSE2 pairs, the scalar tail and the chunking of dynamic R^d.
double old_gap(double q, double lo, double hi) { return q < lo ? lo - q : (q > hi ? q - hi : 0.0); }
double old_mirror_gap(double q, double lo, double hi) { return std::max(std::max(lo + q, -q - hi), 0.0); }
std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

TEST(BoxGaps, SquaresAreTheScalarFormulasBitForBit) {
  Rng rng(5);
  int outside = 0, on_face = 0;
  for (int n = 1; n <= 17; ++n)
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<double> q(n), lo(n), hi(n), plus(n), minus(n);
      for (int i = 0; i < n; ++i) {
        const double a = rng.uniform(-1.0, 1.0), b = rng.uniform(-1.0, 1.0);
        lo[i] = std::min(a, b);
        hi[i] = std::max(a, b);
        switch ((trial + i) % 6) {
          case 0:
            q[i] = lo[i];
            break;  // on a face
          case 1:
            q[i] = hi[i];
            break;
          case 2:
            q[i] = trial % 2 ? 0.0 : -0.0, lo[i] = -0.0, hi[i] = 0.0;
            break;
          default:
            q[i] = rng.uniform(-1.5, 1.5);
            break;  // inside or outside
        }
        on_face += q[i] == lo[i] || q[i] == hi[i];
        outside += q[i] < lo[i] || q[i] > hi[i];
      }
      box_gaps::gaps<1>(q.data(), lo.data(), hi.data(), n, plus.data());
      box_gaps::gaps<-1>(q.data(), lo.data(), hi.data(), n, minus.data());
      for (int i = 0; i < n; ++i) {
        const double want = old_gap(q[i], lo[i], hi[i]), mirror = old_mirror_gap(q[i], lo[i], hi[i]);
        ASSERT_EQ(bits(plus[i] * plus[i]), bits(want * want)) << "n = " << n << ", coordinate " << i;
        ASSERT_EQ(bits(0.0 + plus[i]), bits(0.0 + want)) << "n = " << n << ", coordinate " << i;
        ASSERT_EQ(bits(minus[i] * minus[i]), bits(mirror * mirror)) << "n = " << n << ", coordinate " << i;
      }
      // The spaces' bounds, summed in coordinate order, are the old loops'.
      double l2 = 0.0, l1 = 0.0;
      for (int i = 0; i < n; ++i) {
        const double g = old_gap(q[i], lo[i], hi[i]);
        l2 += g * g;
        l1 += g;
      }
      EXPECT_EQ(bits(Euclidean<>(n).box_lower_bound(q.data(), lo.data(), hi.data())), bits(std::sqrt(l2)));
      EXPECT_EQ(bits(Euclidean<kDynamic, Norm::kL1>(n).box_lower_bound(q.data(), lo.data(), hi.data())), bits(l1));
      if (n == 4) {
        double p = 0.0, m = 0.0;
        for (int i = 0; i < 4; ++i) {
          p += old_gap(q[i], lo[i], hi[i]) * old_gap(q[i], lo[i], hi[i]);
          m += old_mirror_gap(q[i], lo[i], hi[i]) * old_mirror_gap(q[i], lo[i], hi[i]);
        }
        EXPECT_EQ(bits(SO3().box_lower_key(q.data(), lo.data(), hi.data())), bits(std::min(p, m)));
      }
    }
  EXPECT_GT(outside, 1000);  // every case was met
  EXPECT_GT(on_face, 1000);
}

// SO(3)'s squared-chord key decides "past the bound" as the exact arc does,
// and box_lower_bound's series stays within 0.1% of that arc.
TEST(SO3, BoxKeyAgreesWithTheArcBound) {
  SO3 s;
  const std::vector<double> q = test::sample_states(s, 400, 11);
  int checked = 0;
  for (int i = 0; i + 3 < 400; i += 4) {
    double lo[4], hi[4];
    for (int c = 0; c < 4; ++c) {
      lo[c] = std::min(q[4 * i + c], q[4 * i + 4 + c]);
      hi[c] = std::max(q[4 * i + c], q[4 * i + 4 + c]);
    }
    for (int j = 0; j < 400; ++j) {
      const double* x = q.data() + 4 * j;
      const double key = s.box_lower_key(x, lo, hi);
      const double arc = 2.0 * std::asin(std::min(1.0, 0.5 * std::sqrt(key))) - 5e-8;
      const double series = s.box_lower_bound(x, lo, hi);
      EXPECT_LE(series, std::max(0.0, arc) + 1e-15);
      if (key <= 1.0) {
        EXPECT_GE(series, arc * (1.0 - 1e-3) - 1e-15);
      }
      if (arc <= 1e-6) continue;
      for (double b : {arc * (1 - 1e-6), arc * (1 + 1e-6)}) {
        EXPECT_EQ(key > SO3::lower_key_limit(b), arc > b) << "key " << key << ", bound " << b;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 10000);
  EXPECT_EQ(SO3::lower_key_limit(std::numbers::pi), std::numeric_limits<double>::infinity());
}

TEST(SO3, AntipodalQuaternionsAreOneRotation) {
  SO3 s;
  const double q[] = {0.1, -0.5, 0.7, std::sqrt(1 - 0.01 - 0.25 - 0.49)};
  const double minus_q[] = {-q[0], -q[1], -q[2], -q[3]};
  EXPECT_NEAR(s.distance(q, minus_q), 0.0, 1e-7);
  // A rotation by angle theta about z is at distance theta / 2 from identity,
  // whichever sign represents it.
  const double identity[] = {0, 0, 0, 1};
  const double theta = 2.5;
  const double rz[] = {0, 0, std::sin(theta / 2), std::cos(theta / 2)};
  const double minus_rz[] = {0, 0, -rz[2], -rz[3]};
  EXPECT_NEAR(s.distance(identity, rz), theta / 2, 1e-12);
  EXPECT_NEAR(s.distance(identity, minus_rz), theta / 2, 1e-12);
  EXPECT_NEAR(s.extent(), kPi / 2, 0);
}

TEST(SO3, InterpolationTakesTheShorterArc) {
  SO3 s;
  const double identity[] = {0, 0, 0, 1};
  const double theta = 0.8;
  // -rz: the same rotation through the far side of the double cover.
  const double minus_rz[] = {0, 0, -std::sin(theta / 2), -std::cos(theta / 2)};
  double mid[4];
  s.interpolate(identity, minus_rz, 0.5, mid);
  EXPECT_NEAR(s.distance(identity, mid), theta / 4, 1e-12);
  EXPECT_NEAR(std::abs(mid[2]), std::sin(theta / 4), 1e-12);
  s.interpolate(identity, identity, 0.3, mid);  // degenerate arc
  EXPECT_NEAR(s.distance(identity, mid), 0.0, 1e-7);
}

TEST(SO3, SamplingIsUniformOverRotations) {
  // The fraction of uniform rotations within r of a fixed one is
  // B_SO3(r) / mu(SO3) = pi (2r - sin 2r) / pi^2.
  SO3 s;
  const int n = 200000;
  const std::vector<double> q = test::sample_states(s, n, 3);
  const double centre[] = {0.5, 0.5, 0.5, 0.5};
  for (double r : {0.2, 0.5, 0.9, 1.3}) {
    int inside = 0;
    for (int i = 0; i < n; ++i) inside += s.distance(centre, q.data() + 4 * i) <= r;
    const double p = (2 * r - std::sin(2 * r)) / kPi;
    EXPECT_NEAR(static_cast<double>(inside) / n, p, 4 * std::sqrt(p * (1 - p) / n)) << "r = " << r;
  }
}

TEST(Product, WeightedSumOfParts) {
  const SE3 se3 = make_se3(2.0, 0.5);
  const double a[] = {0, 0, 0, 0, 0, 0, 1};
  const double theta = 1.0;
  const double b[] = {3, 4, 0, std::sin(theta / 2), 0, 0, std::cos(theta / 2)};
  EXPECT_NEAR(se3.distance(a, b), 2.0 * 5.0 + 0.5 * theta / 2, 1e-12);
  EXPECT_EQ(se3.dimension(), 6);
  EXPECT_EQ(se3.state_size(), 7);
  EXPECT_NEAR(se3.extent(), 2.0 * std::sqrt(3.0) + 0.5 * kPi / 2, 1e-12);
  EXPECT_NEAR(se3.measure(), kPi * kPi, 1e-12);
  EXPECT_THROW(make_se3(0.0, 1.0), std::invalid_argument);
}

TEST(Power, SumOverCopies) {
  const Power<SE2> robots(make_se2(1.0, 0.5), 3, 2.0);
  EXPECT_EQ(robots.dimension(), 9);
  EXPECT_EQ(robots.state_size(), 9);
  const double a[] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  const double b[] = {1, 0, 0, 0, 0, kPi - 0.5, 0, 0, -kPi};
  EXPECT_NEAR(robots.distance(a, b), 2.0 * (1.0 + 0.5 * (kPi - 0.5) + 0.5 * kPi), 1e-12);
  EXPECT_THROW(Power<SO2>(SO2(), 0), std::invalid_argument);
}

// Copies with their own boxes (robot i in its own section): the metric is
// the identical copies', sampling, extent, measure and atoms are each copy's.
TEST(Power, EachCopySamplesAndMeasuresItsOwnBox) {
  Euclidean<2> west, east;
  west.set_bounds({0.0, 0.0}, {1.0, 2.0});
  east.set_bounds({5.0, 0.0}, {8.0, 1.0});
  const Power<Euclidean<2>> own({west, east}, 1.5);
  const Power<Euclidean<2>> same(Euclidean<2>(), 2, 1.5);
  EXPECT_EQ(own.copies(), 2);
  EXPECT_EQ(own.state_size(), 4);
  EXPECT_NEAR(own.extent(), 1.5 * (std::sqrt(5.0) + std::sqrt(10.0)), 1e-12);
  EXPECT_NEAR(own.measure(), 2.0 * 3.0, 1e-12);
  const std::vector<Atom> atoms = own.atoms();
  ASSERT_EQ(atoms.size(), 2u);
  EXPECT_EQ(atoms[0].lower, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(atoms[1].lower, (std::vector<double>{5.0, 0.0}));
  EXPECT_EQ(atoms[1].upper, (std::vector<double>{8.0, 1.0}));
  EXPECT_EQ(atoms[1].weight, 1.5);
  Rng rng(7);
  double x[4], y[4];
  bool east_seen_beyond_west = false;
  for (int i = 0; i < 2000; ++i) {
    own.sample(rng, x);
    own.sample(rng, y);
    ASSERT_TRUE(x[0] >= 0.0 && x[0] <= 1.0 && x[1] >= 0.0 && x[1] <= 2.0) << x[0] << " " << x[1];
    ASSERT_TRUE(x[2] >= 5.0 && x[2] <= 8.0 && x[3] >= 0.0 && x[3] <= 1.0) << x[2] << " " << x[3];
    east_seen_beyond_west = east_seen_beyond_west || x[2] > 7.0;
    EXPECT_EQ(own.distance(x, y), same.distance(x, y));
    EXPECT_EQ(own.distance_within(x, y, 1.0), same.distance_within(x, y, 1.0));
  }
  EXPECT_TRUE(east_seen_beyond_west);
  EXPECT_THROW(Power<Euclidean<2>>(std::vector<Euclidean<2>>{}), std::invalid_argument);
  EXPECT_THROW(Power<RealVector>({RealVector(2), RealVector(3)}), std::invalid_argument);
  EXPECT_THROW(Power<SE2>({make_se2(1.0, 0.5), make_se2(2.0, 0.5)}), std::invalid_argument);  // another metric
}

TEST(Dispatch, PicksTheTypedSpace) {
  auto kind = [](const char* text) {
    return with_space(parse_space_spec(text), [](const auto& s) -> std::string {
      using S = std::decay_t<decltype(s)>;
      if constexpr (std::is_same_v<S, RealVector>)
        return "RealVector";
      else if constexpr (std::is_same_v<S, RealVectorL1>)
        return "RealVectorL1";
      else if constexpr (std::is_same_v<S, SO2>)
        return "SO2";
      else if constexpr (std::is_same_v<S, SO3>)
        return "SO3";
      else if constexpr (std::is_same_v<S, SE2>)
        return "SE2";
      else if constexpr (std::is_same_v<S, SE3>)
        return "SE3";
      else if constexpr (std::is_same_v<S, Torus>)
        return "Torus";
      else if constexpr (std::is_same_v<S, Power<SE2>>)
        return "SE2^m";
      else if constexpr (std::is_same_v<S, Power<SE3>>)
        return "SE3^m";
      else if constexpr (std::is_same_v<S, Power<Euclidean<2>>>)
        return "R2^m";
      else if constexpr (std::is_same_v<S, Power<Euclidean<3>>>)
        return "R3^m";
      else if constexpr (std::is_same_v<S, CompoundSpace>)
        return "Compound";
      else
        return "?";
    });
  };
  EXPECT_EQ(kind("R6"), "RealVector");
  EXPECT_EQ(kind("R4/L1"), "RealVectorL1");
  EXPECT_EQ(kind("SO2"), "SO2");
  EXPECT_EQ(kind("SO3"), "SO3");
  EXPECT_EQ(kind("SE2"), "SE2");
  EXPECT_EQ(kind("SE3:1,0.5"), "SE3");
  EXPECT_EQ(kind("T3"), "Torus");
  EXPECT_EQ(kind("SO2^4"), "Torus");
  EXPECT_EQ(kind("SE2^8"), "SE2^m");
  EXPECT_EQ(kind("SE3^2"), "SE3^m");
  EXPECT_EQ(kind("R2^4"), "R2^m");
  EXPECT_EQ(kind("R3:2^2"), "R3^m");
  EXPECT_EQ(kind("R2:1xSO2:0.5xR3"), "Compound");
  EXPECT_EQ(kind("SO3:2"), "Compound");
}

TEST(Dispatch, TypedSpaceMatchesTheSpecAtoms) {
  for (const char* text : {"R6", "R4/L1", "SO3", "SE2", "SE3:1,0.5", "T3:0.2", "SE2^8", "SE3:2,0.1^2", "R2^4", "R3:2^2",
                           "R2:1xSO2:0.5xR3", "SO3:2", "R5:3"}) {
    const SpaceSpec spec = parse_space_spec(text);
    const CompoundSpace reference(spec.atoms());
    with_space(spec, [&](const auto& s) {
      ASSERT_EQ(s.state_size(), reference.state_size()) << text;
      ASSERT_EQ(s.dimension(), reference.dimension()) << text;
      const std::vector<double> x = test::sample_states(reference, 40, 5);
      for (int i = 0; i + 1 < 40; ++i) {
        const double* a = x.data() + i * s.state_size();
        const double* b = a + s.state_size();
        EXPECT_NEAR(s.distance(a, b), reference.distance(a, b), 1e-12) << text;
      }
      EXPECT_NEAR(s.extent(), reference.extent(), 1e-12) << text;
    });
  }
}

}  // namespace
}  // namespace nncd

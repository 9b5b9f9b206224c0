// The runtime space spec: every form of the grammar in space/spec.hpp,
// OMPL's default weights, canonical round trips, and errors that name the
// position.

#include <gtest/gtest.h>

#include "nncd/core/error.hpp"
#include "nncd/space/spec.hpp"

namespace nncd {
namespace {

std::string kinds(const std::vector<Atom>& atoms) {
  std::string out;
  for (const Atom& a : atoms) {
    if (!out.empty()) out += ' ';
    out += a.spec();
  }
  return out;
}

TEST(Spec, ParsesEveryForm) {
  struct Case {
    const char* text;
    const char* atoms;
    int dimension;
  };
  const Case cases[] = {
      {"R6", "R6:1", 6},
      {"R4/L1", "R4/L1:1", 4},
      {"R4/L2:3", "R4:3", 4},
      {"SO2", "SO2:1", 1},
      {"SO3:0.5", "SO3:0.5", 3},
      {"T3", "SO2:1 SO2:1 SO2:1", 3},
      {"T2:0.25", "SO2:0.25 SO2:0.25", 2},
      {"SE2", "R2:1 SO2:0.5", 3},
      {"SE3", "R3:1 SO3:1", 6},
      {"SE3:1,0.5", "R3:1 SO3:0.5", 6},
      {"SE2^3", "R2:1 SO2:0.5 R2:1 SO2:0.5 R2:1 SO2:0.5", 9},
      {"R2:1xSO2:0.5xR3", "R2:1 SO2:0.5 R3:1", 6},
      {" SE2 x SE2:2,1 ", "R2:1 SO2:0.5 R2:2 SO2:1", 6},
      {"R3^2xSO3:2", "R3:1 R3:1 SO3:2", 9},
      {"SE3:1e-1,2.5e0", "R3:0.1 SO3:2.5", 6},
  };
  for (const Case& c : cases) {
    const SpaceSpec spec = parse_space_spec(c.text);
    const std::vector<Atom> atoms = spec.atoms();
    EXPECT_EQ(kinds(atoms), c.atoms) << c.text;
    EXPECT_EQ(dimension_of(atoms), c.dimension) << c.text;
  }
}

TEST(Spec, OffsetsFollowTheStateLayout) {
  const std::vector<Atom> atoms = parse_space_spec("SE3^2xSO2xR2").atoms();
  ASSERT_EQ(atoms.size(), 6u);
  const int offsets[] = {0, 3, 7, 10, 14, 15};
  for (std::size_t i = 0; i < atoms.size(); ++i) EXPECT_EQ(atoms[i].offset, offsets[i]) << i;
  EXPECT_EQ(state_size_of(atoms), 17);
}

TEST(Spec, EuclideanComponentsSpanTheUnitCube) {
  for (const Atom& a : parse_space_spec("R3xSE2").atoms()) {
    if (a.compact()) continue;
    EXPECT_EQ(a.lower, std::vector<double>(a.dim, 0.0));
    EXPECT_EQ(a.upper, std::vector<double>(a.dim, 1.0));
  }
}

TEST(Spec, CanonicalTextRoundTrips) {
  for (const char* text : {"R6", "SE2", "SE3:1,0.5", "SE2^8", "R2:1xSO2:0.5xR3", "R4/L1", "T3", "SO3:0.3^2xR1"}) {
    const SpaceSpec spec = parse_space_spec(text);
    const std::string canonical = spec.to_string();
    EXPECT_EQ(parse_space_spec(canonical).to_string(), canonical) << text;
    EXPECT_EQ(kinds(parse_space_spec(canonical).atoms()), kinds(spec.atoms())) << text;
  }
  EXPECT_EQ(parse_space_spec("SE2^8").to_string(), "SE2:1,0.5^8");
  EXPECT_EQ(parse_space_spec("R4/L1").to_string(), "R4/L1:1");
}

TEST(Spec, ErrorsNameThePosition) {
  struct Case {
    const char* text;
    int position;
    const char* expected;
  };
  const Case cases[] = {
      {"", 1, "expected a component"},
      {"Q3", 1, "expected a component"},
      {"R", 2, "dimension after 'R'"},
      {"R0", 2, "whole number from 1"},
      {"R3/L3", 4, "'L1' or 'L2'"},
      {"SE3:1,x", 7, "positive finite weight"},
      {"SE3:2", 6, "two weights"},
      {"SO2:1,2", 6, "one weight"},
      {"SO2:-1", 5, "positive finite weight"},
      {"SO2:0", 5, "positive finite weight"},
      {"SO2:nan", 5, "positive finite weight"},
      {"SO2:inf", 5, "positive finite weight"},
      {"R3x", 4, "expected a component"},
      {"R3 SO3", 4, "expected 'x'"},
      {"SE2^", 5, "number of copies"},
      {"SE2^0", 5, "whole number"},
      {"T99999999999", 2, "whole number"},
      {"R60000xR60000", 14, "too large"},
  };
  for (const Case& c : cases) {
    try {
      parse_space_spec(c.text);
      ADD_FAILURE() << "accepted '" << c.text << "'";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("position " + std::to_string(c.position) + " "), std::string::npos)
          << c.text << ": " << message;
      EXPECT_NE(message.find(c.expected), std::string::npos) << c.text << ": " << message;
      EXPECT_NE(message.find(std::string("'") + c.text + "'"), std::string::npos) << message;
    }
  }
}

}  // namespace
}  // namespace nncd

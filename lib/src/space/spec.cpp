#include "nncd/space/spec.hpp"

#include <charconv>
#include <cmath>
#include <string>

#include "nncd/core/error.hpp"
#include "nncd/core/format.hpp"

namespace nncd {
namespace {

class SpecParser {
 public:
  explicit SpecParser(std::string_view text) : text_(text) {}

  SpaceSpec parse() {
    SpaceSpec spec;
    skip_space();
    if (at_end()) fail("expected a component (R<d>, R<d>/L1, SO2, SO3, T<d>, SE2 or SE3)");
    long long dimension = 0;
    for (;;) {
      spec.components.push_back(component());
      const SpecComponent& c = spec.components.back();
      dimension += static_cast<long long>(dimension_of(c.atoms())) * c.copies;
      if (dimension > kMaxSpecDimension)
        fail("the space is too large (more than " + std::to_string(kMaxSpecDimension) + " dimensions)");
      skip_space();
      if (at_end()) break;
      if (!accept('x')) fail("expected 'x' between components, ':' before weights, or '^' before a count");
    }
    return spec;
  }

 private:
  SpecComponent component() {
    skip_space();
    SpecComponent c;
    if (accept_word("SE2")) {
      c.base = SpecBase::kSE2;
    } else if (accept_word("SE3")) {
      c.base = SpecBase::kSE3;
    } else if (accept_word("SO2")) {
      c.base = SpecBase::kSO2;
    } else if (accept_word("SO3")) {
      c.base = SpecBase::kSO3;
    } else if (accept('R')) {
      c.base = SpecBase::kR;
      c.n = count("a dimension after 'R' (R3 is 3-dimensional Euclidean space)");
      if (accept('/')) {
        if (accept_word("L1"))
          c.l1 = true;
        else if (!accept_word("L2"))
          fail("expected 'L1' or 'L2' after '/'");
      }
    } else if (accept('T')) {
      c.base = SpecBase::kTorus;
      c.n = count("a dimension after 'T' (T3 is the 3-torus)");
    } else {
      fail("expected a component (R<d>, R<d>/L1, SO2, SO3, T<d>, SE2 or SE3)");
    }
    const bool rigid = c.base == SpecBase::kSE2 || c.base == SpecBase::kSE3;
    skip_space();
    if (accept(':')) {
      c.weights.push_back(weight());
      skip_space();
      if (rigid) {
        if (!accept(',')) fail("expected ',' and a rotation weight: SE2 and SE3 take two weights, w1,w2");
        c.weights.push_back(weight());
      } else if (peek() == ',') {
        fail("this component takes one weight; only SE2 and SE3 take two");
      }
    } else if (rigid) {
      c.weights = {1.0, c.base == SpecBase::kSE2 ? 0.5 : 1.0};
    } else {
      c.weights = {1.0};
    }
    skip_space();
    if (accept('^')) c.copies = count("a number of copies after '^'");
    return c;
  }

  int count(const std::string& what) {
    skip_space();
    const std::size_t start = pos_;
    while (!at_end() && text_[pos_] >= '0' && text_[pos_] <= '9') ++pos_;
    if (pos_ == start) fail("expected " + what);
    long long value = 0;
    const auto result = std::from_chars(text_.data() + start, text_.data() + pos_, value);
    if (result.ec != std::errc() || value < 1 || value > kMaxSpecDimension) {
      pos_ = start;
      fail("expected a whole number from 1 to " + std::to_string(kMaxSpecDimension) + " for " + what);
    }
    return static_cast<int>(value);
  }

  double weight() {
    skip_space();
    double value = 0.0;
    const auto result = std::from_chars(text_.data() + pos_, text_.data() + text_.size(), value);
    if (result.ec != std::errc() || !std::isfinite(value) || !(value > 0.0)) fail("expected a positive finite weight");
    pos_ = static_cast<std::size_t>(result.ptr - text_.data());
    return value;
  }

  void skip_space() {
    while (!at_end() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  }
  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return at_end() ? '\0' : text_[pos_]; }
  bool accept(char ch) {
    if (peek() != ch) return false;
    ++pos_;
    return true;
  }
  bool accept_word(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) return false;
    pos_ += word.size();
    return true;
  }

  [[noreturn]] void fail(const std::string& expected) const {
    std::string found = at_end() ? std::string("the end") : "'" + std::string(1, text_[pos_]) + "'";
    throw InputError("space spec '" + std::string(text_) + "': at position " + std::to_string(pos_ + 1) + " (found " +
                     found + "): " + expected);
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

}  // namespace

std::vector<Atom> SpecComponent::atoms() const {
  auto euclidean = [](int d, AtomKind kind, double w) { return Atom{kind, d, w, 0, {}, {}}; };
  std::vector<Atom> out;
  switch (base) {
    case SpecBase::kR:
      out.push_back(euclidean(n, l1 ? AtomKind::kEuclideanL1 : AtomKind::kEuclideanL2, weights[0]));
      break;
    case SpecBase::kSO2:
      out.push_back(Atom{AtomKind::kSO2, 1, weights[0], 0, {}, {}});
      break;
    case SpecBase::kSO3:
      out.push_back(Atom{AtomKind::kSO3, 3, weights[0], 0, {}, {}});
      break;
    case SpecBase::kTorus:
      for (int i = 0; i < n; ++i) append_atoms(out, {Atom{AtomKind::kSO2, 1, weights[0], 0, {}, {}}}, 1.0);
      break;
    case SpecBase::kSE2:
      out.push_back(euclidean(2, AtomKind::kEuclideanL2, weights[0]));
      append_atoms(out, {Atom{AtomKind::kSO2, 1, weights[1], 0, {}, {}}}, 1.0);
      break;
    case SpecBase::kSE3:
      out.push_back(euclidean(3, AtomKind::kEuclideanL2, weights[0]));
      append_atoms(out, {Atom{AtomKind::kSO3, 3, weights[1], 0, {}, {}}}, 1.0);
      break;
  }
  for (Atom& a : out)
    if (a.kind == AtomKind::kEuclideanL2 || a.kind == AtomKind::kEuclideanL1) {
      a.lower.assign(a.dim, 0.0);
      a.upper.assign(a.dim, 1.0);
    }
  return out;
}

std::string SpaceSpec::to_string() const {
  std::string out;
  for (const SpecComponent& c : components) {
    if (!out.empty()) out += 'x';
    switch (c.base) {
      case SpecBase::kR:
        out += 'R' + std::to_string(c.n) + (c.l1 ? "/L1" : "");
        break;
      case SpecBase::kSO2:
        out += "SO2";
        break;
      case SpecBase::kSO3:
        out += "SO3";
        break;
      case SpecBase::kTorus:
        out += 'T' + std::to_string(c.n);
        break;
      case SpecBase::kSE2:
        out += "SE2";
        break;
      case SpecBase::kSE3:
        out += "SE3";
        break;
    }
    for (std::size_t i = 0; i < c.weights.size(); ++i) out += (i == 0 ? ':' : ',') + format_number(c.weights[i]);
    if (c.copies > 1) out += '^' + std::to_string(c.copies);
  }
  return out;
}

std::vector<Atom> SpaceSpec::atoms() const {
  std::vector<Atom> out;
  for (const SpecComponent& c : components) {
    const std::vector<Atom> one = c.atoms();
    for (int i = 0; i < c.copies; ++i) append_atoms(out, one, 1.0);
  }
  return out;
}

SpaceSpec parse_space_spec(std::string_view text) { return SpecParser(text).parse(); }

}  // namespace nncd

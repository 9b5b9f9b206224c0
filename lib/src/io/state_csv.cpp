#include "nncd/io/state_csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>

#include "nncd/core/error.hpp"
#include "nncd/space/so2.hpp"

namespace nncd {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

}  // namespace

StateStore read_states_csv(std::istream& in, const std::vector<Atom>& atoms, const std::string& source) {
  const int size = state_size_of(atoms);
  StateStore store(size);
  std::vector<double> state(size);
  std::string line;
  long long number = 0;
  auto fail = [&](const std::string& what) -> void {
    throw InputError(source + ":" + std::to_string(number) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++number;
    std::string_view text(line);
    if (const auto hash = text.find('#'); hash != std::string_view::npos) text = text.substr(0, hash);
    text = trim(text);
    if (text.empty()) continue;
    int count = 0;
    for (;;) {
      const auto comma = text.find(',');
      const std::string_view token = trim(text.substr(0, comma));
      if (count == size) fail("expected " + std::to_string(size) + " numbers per state, found more");
      double value = 0.0;
      const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
      if (token.empty() || ec != std::errc() || end != token.data() + token.size() || !std::isfinite(value))
        fail("expected a finite number as value " + std::to_string(count + 1) + ", found '" + std::string(token) + "'");
      state[count++] = value;
      if (comma == std::string_view::npos) break;
      text = text.substr(comma + 1);
    }
    if (count != size) fail("expected " + std::to_string(size) + " numbers per state, found " + std::to_string(count));
    for (const Atom& a : atoms) {
      double* x = state.data() + a.offset;
      if (a.kind == AtomKind::kSO2) x[0] = wrap_angle(x[0]);
      if (a.kind == AtomKind::kSO3) {
        const double norm = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]);
        if (!(std::abs(norm - 1.0) <= kQuaternionNormTolerance))
          fail("the quaternion at values " + std::to_string(a.offset + 1) + "-" + std::to_string(a.offset + 4) +
               " has norm " + std::to_string(norm) + ", expected 1 (within 1e-6)");
        for (int k = 0; k < 4; ++k) x[k] /= norm;
      }
    }
    store.add(state.data());
  }
  if (in.bad()) fail("read error");
  return store;
}

StateStore read_states_csv_file(const std::string& path, const std::vector<Atom>& atoms) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the file");
  return read_states_csv(in, atoms, path);
}

}  // namespace nncd

// The profiler's clock calibration and TimedChecker's batch timing.

#include "nncd/profile/profiler.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "nncd/profile/timed_checker.hpp"

namespace nncd {

namespace {

using Clock = Profiler::Clock;

double median(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

double calibrate_clock_overhead_ns() {
  // The median of many back-to-back pairs: robust to interrupts and to the
  // first calls faulting in the vDSO page.
  constexpr int kWarmup = 1000, kTrials = 20001;
  for (int i = 0; i < kWarmup; ++i) {
    const auto t0 = Clock::now();
    const auto t1 = Clock::now();
    if (t1 < t0) std::abort();  // keeps the reads; steady_clock never goes back
  }
  std::vector<double> ns(kTrials);
  for (double& x : ns) {
    const auto t0 = Clock::now();
    const auto t1 = Clock::now();
    x = std::chrono::duration<double, std::nano>(t1 - t0).count();
  }
  return median(ns);
}

CheckStats minus(const CheckStats& a, const CheckStats& b) {
  return {a.calls - b.calls,
          a.invalid - b.invalid,
          a.out_of_bounds - b.out_of_bounds,
          a.narrow_phase - b.narrow_phase,
          a.certified_free - b.certified_free,
          a.certified_contact - b.certified_contact};
}

CheckStats plus(const CheckStats& a, const CheckStats& b) {
  return {a.calls + b.calls,
          a.invalid + b.invalid,
          a.out_of_bounds + b.out_of_bounds,
          a.narrow_phase + b.narrow_phase,
          a.certified_free + b.certified_free,
          a.certified_contact + b.certified_contact};
}

}  // namespace

// ---------------------------------------------------------------- Profiler

double Profiler::clock_overhead_ns() {
  static const double overhead = calibrate_clock_overhead_ns();
  return overhead;
}

Profiler::Profiler(bool enabled) : enabled_(enabled) {
  if (enabled_) {
    profile_.clock_overhead_ns = clock_overhead_ns();
    overhead_s_ = profile_.clock_overhead_ns * 1e-9;
  }
}

void Profiler::start() {
  started_ = Clock::now();
  running_ = true;
}

void Profiler::stop() {
  if (running_) {
    profile_.total_seconds += std::chrono::duration<double>(Clock::now() - started_).count();
    running_ = false;
  }
  for (auto& [owner, f] : finishers_) f();
}

void Profiler::on_stop(const void* owner, std::function<void()> f) { finishers_.emplace_back(owner, std::move(f)); }

void Profiler::forget(const void* owner) {
  std::erase_if(finishers_, [owner](const auto& entry) { return entry.first == owner; });
}

// ------------------------------------------------------------ TimedChecker

TimedChecker::TimedChecker(Checker& inner, Profiler& profiler, std::span<const double> probe_states, CdTiming timing,
                           std::uint64_t seed)
    : inner_(inner), profiler_(profiler), rng_(seed) {
  const auto n = static_cast<std::size_t>(inner_.state_size());
  if (probe_states.size() % n != 0)
    throw std::invalid_argument("TimedChecker: probe states are not a whole number of states");
  if (profiler_.enabled()) {
    switch (timing) {
      case CdTiming::kCallByCall:
        timed_each_ = true;
        break;
      case CdTiming::kBatch:
        batch_ = true;
        break;
      case CdTiming::kAuto:
        if (!probe_states.empty()) {
          // A few hundred states, repeated to 1024 calls a pass: enough to
          // tell 5 ns from 500 ns without delaying the run.
          probe_ns_ = batch_ns_per_call(inner_, probe_states, 5, 1024);
          batch_ = probe_ns_ < kBatchFactor * Profiler::clock_overhead_ns();
        }
        timed_each_ = !batch_;
        break;
    }
  }
  base_ = inner_.stats();  // after the probe: stats() counts only the planner's calls
  if (batch_) reservoir_.resize(kReservoir * n);
  // Every mode: stop() also refreshes stats() from the wrapped checker.
  profiler_.on_stop(this, [this] { finish(); });
}

TimedChecker::~TimedChecker() { profiler_.forget(this); }

void TimedChecker::keep(const double* state) {
  const auto n = static_cast<std::size_t>(inner_.state_size());
  const auto k = static_cast<double>(kReservoir);
  auto u = [this] { return 1.0 - rng_.uniform01(); };  // (0, 1]
  if (kept_ < kReservoir) {
    std::copy(state, state + n, reservoir_.begin() + static_cast<std::ptrdiff_t>(kept_ * n));
    if (++kept_ < kReservoir) {
      next_keep_ = calls_ + 1;  // the first kReservoir calls are all kept
      return;
    }
    w_ = std::exp(std::log(u()) / k);
  } else {
    const auto slot = static_cast<std::size_t>(rng_.below(kReservoir));
    std::copy(state, state + n, reservoir_.begin() + static_cast<std::ptrdiff_t>(slot * n));
    w_ *= std::exp(std::log(u()) / k);
  }
  // Algorithm L: the next replacement is a geometric skip away.
  const double skip = std::floor(std::log(u()) / std::log1p(-w_));
  next_keep_ = skip < 1e18 ? calls_ + static_cast<std::uint64_t>(skip) + 1 : std::numeric_limits<std::uint64_t>::max();
}

double TimedChecker::batch_ns_per_call(Checker& checker, std::span<const double> states, int passes,
                                       std::size_t min_calls) {
  const auto n = static_cast<std::size_t>(checker.state_size());
  const std::size_t count = states.size() / n;
  if (count == 0 || passes < 1) return 0.0;
  const std::size_t reps = std::max<std::size_t>(1, (min_calls + count - 1) / count);
  const double overhead = Profiler::clock_overhead_ns();
  std::size_t sink = 0;
  auto pass = [&] {
    for (std::size_t r = 0; r < reps; ++r)
      for (std::size_t i = 0; i < count; ++i) sink += checker.valid(states.data() + i * n);
  };
  pass();  // warm-up: caches, branch predictors, lazily built scratch
  std::vector<double> per_call(static_cast<std::size_t>(passes));
  for (double& x : per_call) {
    const auto t0 = Clock::now();
    pass();
    const auto t1 = Clock::now();
    const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count() - overhead;
    x = std::max(ns, 0.0) / static_cast<double>(reps * count);
  }
  volatile std::size_t keep = sink;  // the answers are used
  (void)keep;
  return median(per_call);
}

void TimedChecker::finish() {
  if (batch_) {
    const std::uint64_t calls = calls_ - finished_calls_, in_lp = calls_in_lp_ - finished_in_lp_;
    finished_calls_ = calls_;
    finished_in_lp_ = calls_in_lp_;
    if (calls > 0 && kept_ > 0) {
      const auto n = static_cast<std::size_t>(inner_.state_size());
      const CheckStats before = inner_.stats();
      batch_ns_ = batch_ns_per_call(inner_, std::span<const double>(reservoir_.data(), kept_ * n), kPasses);
      timing_ = plus(timing_, minus(inner_.stats(), before));
      profiler_.add(Primitive::kCd, static_cast<double>(calls) * batch_ns_ * 1e-9, 0);
      profiler_.add(Primitive::kCdInLp, static_cast<double>(in_lp) * batch_ns_ * 1e-9, 0);

      char line[256];
      std::snprintf(line, sizeof line,
                    "cd: batch-timed (%s), %.2f ns/call over %zu sampled states x %d passes "
                    "(each >= %zu calls); clock overhead %.1f ns%s\n",
                    inner_.name().c_str(), batch_ns_, kept_, kPasses, kMinBatchCalls, Profiler::clock_overhead_ns(),
                    probe_ns_ > 0.0 ? "" : "; batch forced");
      std::string& notes = profiler_.profile().timing_notes;
      // One line per checker, rewritten in place by each finish() while it
      // is still where we left it.
      if (note_pos_ != std::string::npos && notes.compare(note_pos_, note_.size(), note_) == 0) {
        notes.replace(note_pos_, note_.size(), line);
      } else {
        note_pos_ = notes.size();
        notes += line;
      }
      note_ = line;
    }
  }
  sync_stats();
}

void TimedChecker::sync_stats() {
  const CheckStats grown = minus(minus(inner_.stats(), base_), timing_);
  // calls and invalid are kept live; the rest only the wrapped checker knows.
  const std::uint64_t calls = stats_.calls, invalid = stats_.invalid;
  stats_ = grown;
  stats_.calls = calls;
  stats_.invalid = invalid;
}

}  // namespace nncd

#pragma once
// Printing and checking helpers shared by the gate tests.
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "odometry_harness.hpp"
#include "switching.hpp"

namespace afrlio::odometry_test {

inline const MethodResult& result_of(const std::vector<MethodResult>& results, fusion::Method m) {
  for (const auto& r : results)
    if (r.method == m) return r;
  throw std::invalid_argument("no result for that method");
}

inline void print_summary(const char* scene, const std::vector<MethodResult>& results) {
  for (const auto& r : results) {
    std::size_t radar = 0;
    for (const auto& f : r.frames) radar += f.mode == fusion::Mode::kRadar;
    std::printf("[%s] %-6s frames %zu length %.1f m APE %.3f m end drift %.3f m (%.2f%%) radar-mode frames %zu "
                "switches %llu\n",
                scene, method_name(r.method), r.frames.size(), path_length(r.frames), ape_rmse(r.frames),
                end_drift(r.frames), 100.0 * end_drift(r.frames) / path_length(r.frames), radar,
                static_cast<unsigned long long>(r.counters.switches));
  }
}

// Runs the scene with the given methods (default options otherwise) and prints the summary: the
// set-up of every gate test.
inline std::vector<MethodResult> run_gate_scene(const char* name, const Scene& scene,
                                                std::vector<fusion::Method> methods) {
  RunOptions o;
  o.methods = std::move(methods);
  auto out = run_scene(scene, o);
  print_summary(name, out);
  return out;
}

// The switching gate: the simulator reports at least one sustained degradation, and for each
// stretch the method enters radar mode within 0.5 s of its onset and, when the run goes on for
// 2 s after its recovery, is back in LiDAR mode within 2 s of it (one line printed per stretch).
// The stretches go to `spans` when given. Call it in ASSERT_NO_FATAL_FAILURE.
inline void expect_switches_with_degradation(const char* scene, const MethodResult& r,
                                             std::vector<DegradedSpan>* spans = nullptr) {
  const std::vector<DegradedSpan> found = degraded_spans(r.frames);
  if (spans) *spans = found;
  ASSERT_FALSE(found.empty()) << "the simulator reports no sustained degradation";
  for (const auto& s : found) {
    const auto in = first_in_mode(r.frames, s.onset - 0.5, fusion::Mode::kRadar);
    ASSERT_TRUE(in.has_value());
    const auto back = first_in_mode(r.frames, *in, fusion::Mode::kLidar);
    std::printf("[%s] degraded %.1f..%.1f s: radar mode from %.1f s (%+.2f s), LiDAR again at %s\n", scene,
                s.onset, s.recovery, *in, *in - s.onset, back ? std::to_string(*back).c_str() : "never");
    EXPECT_LE(*in - s.onset, 0.5);
    EXPECT_GE(*in - s.onset, -0.5);
    if (s.recovery < r.frames.back().t - 2.0) {
      ASSERT_TRUE(back.has_value());
      EXPECT_LE(*back - s.recovery, 2.0);
      EXPECT_GE(*back - s.recovery, -0.5);
    }
  }
}

}  // namespace afrlio::odometry_test

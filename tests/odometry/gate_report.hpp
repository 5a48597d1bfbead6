#pragma once
// Printing and checking helpers shared by the gate tests.
#include <cstdio>
#include <utility>
#include <vector>

#include "odometry_harness.hpp"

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

}  // namespace afrlio::odometry_test

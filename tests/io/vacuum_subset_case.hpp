#pragma once
// The vacuum flight of the subset-simulation tests (analysis_campaign_test.cpp, and the resume
// test in campaign_test.cpp): no air, no gravity, the plate flies straight to the plane x = 10 m
// in T = 0.5 s, y there is y0 + vy T with y0 ~ N(0, 0.5 m) and vy ~ N(0, 1 m/s), and the event
// is a hit on the strip y >= 2.5 m (with `fast`: and a speed >= 20.155644 m/s, |vy| >= 2.5 m/s).
#include <string>

namespace icetraj::io {

/// The case text for a seed and N per level; fast: the strip's criterion `fast` is the event's too.
inline std::string vacuumSubsetCase(int seed, int samples_per_level, bool fast) {
  return std::string(R"(schema: 1
model: 3dof
flowfield: {type: uniform, velocity: [0, 0, 0]}
gravity: [0, 0, 0]
fragment: {shape: square_plate, length: 0.1 m, thickness: 0.01 m}
aero: {model: none}
release: {position: [0, 0, 0], velocity: [20 m/s, 0, 0]}
integration: {dt: 2e-3 s, t_max: 2 s}
stop: {plane: {axis: x, at: 10 m}}
targets:
  - name: strip
    circle: {center: [10 m, 12.5 m, 0], diameter: 20 m}
)") + (fast ? "    criteria: [{name: fast, speed: \">= 20.155644 m/s\"}]\n" : "") +
         "monte_carlo:\n  seed: " + std::to_string(seed) +
         "\n  method: subset_simulation\n  subset: {target: strip, " + (fast ? "criterion: fast, " : "") +
         "samples_per_level: " + std::to_string(samples_per_level) + R"(}
  vary:
    release.position[1]: {normal: [0 m, 0.5 m]}
    release.velocity[1]: {normal: [0 m/s, 1 m/s]}
output: {trajectories: 0}
)";
}

}  // namespace icetraj::io

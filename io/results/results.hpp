#pragma once
// What a campaign produces, before it is written: one SampleResult per sample and, for the
// first output.trajectories samples, the trajectory at every step. Plain data (SI, radians).
#include <cstdint>
#include <string>
#include <vector>

#include "kernel/types.hpp"

namespace icetraj::io {

using kernel::Vec3;

/// The fate of one Monte Carlo sample (a row of samples.csv).
struct SampleResult {
  std::int64_t sample = 0;          // sample index, from 0
  std::vector<double> varied;       // values of monte_carlo.vary keys, in their order, SI
  kernel::Status status = kernel::Status::Active;
  double t = 0;                     // s: time of the event (crossing, impact, ...) or of the end
  Vec3 position{0, 0, 0};           // m: crossing point on the stop plane, impact point, or final
  Vec3 velocity{0, 0, 0};           // m/s: fragment velocity there (airplane frame)
  double speed_rel = 0;             // m/s: speed relative to the air there
  double kinetic_energy = 0;        // J: translational 1/2 m |v|^2 (airplane frame)
  double mass = 0;                  // kg
  std::vector<std::uint8_t> hits;   // one 0/1 per target, in case order
  /// One 0/1 per (target, criterion) pair (criterionColumns, io/results/criteria_eval.hpp): the
  /// target hit and the criterion holds; empty when no target has criteria.
  std::vector<std::uint8_t> criteria;
  std::vector<double> release;      // release.region: x0, y0, z0 (m) and, for a boundary, the face id
  std::string reason;               // failed: why (empty otherwise)
};

/// One recorded point of a trajectory (a row of trajectories/sample_<i>.csv).
struct TrajectoryPoint {
  double t = 0;
  Vec3 position{0, 0, 0};       // m
  Vec3 velocity{0, 0, 0};       // m/s
  double alpha = 0;             // rad
  double speed_rel = 0;         // m/s
  double cl = 0, cd = 0, cm = 0;
  // 3/4-DOF
  double delta = 0;             // rad
  double delta_rate = 0;        // rad/s
  // 6-DOF
  kernel::Quat q{1, 0, 0, 0};
  Vec3 body_rates{0, 0, 0};     // rad/s: P, Q, R
  double psi = 0, theta = 0, phi = 0, beta = 0;  // rad
};

struct Trajectory {
  std::int64_t sample = 0;
  std::vector<TrajectoryPoint> points;
};

}  // namespace icetraj::io

#pragma once
// Classical fixed-step RK4 over a ParticleBatch, all lanes in lockstep (thesis: TINC = 1e-4 s).
// The model and aerodynamics are chosen once, at construction: each (model, aero, flowfield kind)
// combination is its own instantiated kernel, so the per-lane loop has no switch and no virtual call.
//
// Events, per lane: crossing of the stop plane (located inside the step on the cubic Hermite
// interpolant of position and velocity), a wall or domain exit reported by the flowfield (located by
// bisection on the same interpolant), t_max, and a non-finite state (status Failed, the batch goes
// on). The empirical plate curves jump at 35 and 90 deg: a lane whose aerodynamic piece changes
// during a step is re-integrated with the piece held fixed up to the switch, located on the
// Hermite interpolant, and the new piece after it (discontinuity locking).
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>

#include "kernel/aero_table.hpp"
#include "kernel/aero_table6.hpp"
#include "kernel/batch.hpp"
#include "kernel/flowfield.hpp"
#include "kernel/types.hpp"

namespace icetraj::kernel {

/// The plane where trajectories end (thesis XSTOP): a point and a unit normal.
struct StopPlane {
  Vec3 point{0, 0, 0};
  Vec3 normal{1, 0, 0};
};

struct IntegratorConfig {
  Model model = Model::Dof3;
  AeroModel aero = AeroModel::FlatPlateEmpirical;
  double dt = 1e-4;                       // s
  double t_max = 5.0;                     // s
  Vec3 gravity{0, -9.80665, 0};           // m/s^2, airplane frame
  double air_density = 1.225;             // kg/m^3, when the flowfield gives none
  double side_force_coefficient = 0.0125; // 4-DOF CD0, eqs 3.62-3.63
  double sphere_drag_coefficient = 1.0;   // sphere_drag
  double quaternion_gain = 1.0;           // eq 3.45a drift-correction gain (thesis: 1)
  const AeroTable1D* table = nullptr;     // aero table (not owned)
  const AeroTable6* table6 = nullptr;     // aero table6 (not owned)
  std::optional<StopPlane> stop_plane;
  bool stop_on_impact = true;             // a wall flag ends the lane (else it flies on)
  bool locate_switches = true;            // discontinuity locking for the plate curves
};

/// Aerodynamic quantities of one lane, for trajectory output.
struct LaneDiagnostics {
  double alpha = 0, beta = 0;  // rad
  double speed_rel = 0;        // m/s
  double cl = 0, cd = 0, cm = 0;
  Vec3 air{0, 0, 0};           // air velocity at the lane, m/s
};

/**
 * Advances batches of fragments against a flowfield.
 * Const and thread-safe: several threads may step their own batches with one Integrator.
 */
class Integrator {
 public:
  /// @warning flow (and the tables in cfg) must outlive the Integrator.
  Integrator(const IntegratorConfig& cfg, const FlowField& flow);
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// One RK4 step of every active lane; lanes that finish get their status and event.
  void step(ParticleBatch& batch) const;

  /// Steps until no lane is active (or max_steps), calling observer(batch) after each step.
  template <class Observer>
  std::int64_t run(ParticleBatch& batch, Observer&& observer,
                   std::int64_t max_steps = std::numeric_limits<std::int64_t>::max()) const {
    std::int64_t n = 0;
    while (n < max_steps && batch.activeCount() > 0) {
      step(batch);
      ++n;
      observer(batch);
    }
    return n;
  }
  std::int64_t run(ParticleBatch& batch) const {
    return run(batch, [](ParticleBatch&) {});
  }

  /**
   * Steps the active lanes, each by whole steps of dt, while its own time t stays within t_end:
   * a lane is due while t + dt <= t_end + 1e-6 dt (the slack absorbs the round-off that adding dt
   * step by step leaves in t, so that a t_end a whole number of steps ahead gives that many steps).
   * Lanes of one time step together; a lane behind the others steps alone (the others wait) until
   * it is no longer due. What a lane goes through depends on its own state and time only, so
   * calls to t_1 < t_2 < ... < T give every lane the steps, bits and events of one call to T (as a
   * host solver that advances the fragments once per time step of its own needs). Returns the
   * steps taken (batch steps, not lane steps).
   */
  std::int64_t advance(ParticleBatch& batch, double t_end) const;

  /// Angle of attack, coefficients and relative speed of lane i in its current state.
  LaneDiagnostics diagnose(const ParticleBatch& batch, std::size_t i) const;
  /// The same for a given state (e.g. an event state).
  LaneDiagnostics diagnose(const ParticleBatch& batch, std::size_t i, const FragmentState& s) const;
  /// Air velocity at one point (scalar query of the flowfield).
  Vec3 airVelocity(const Vec3& p) const;

  const IntegratorConfig& config() const { return cfg_; }
  const FlowField& flow() const { return flow_; }

  struct Impl;

 private:
  IntegratorConfig cfg_;
  const FlowField& flow_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace icetraj::kernel

# Damage criteria on the headline campaign (issue 18 part 2): cases/wing_iced.yaml (read its
# header: the iced GLC-305 wing, 6-DOF plates, the illustrative engine inlet) with criteria on the
# inlet target, the exceedance curves of kinetic energy and mass (exceedance.csv, plots/exceedance.png)
# and a stop rule on P(hit and damaging). Only the targets and monte_carlo.stop_when differ from
# wing_iced.yaml; its first samples are wing_iced's (same seed and draws), the run stops early.
# Thresholds, sized for these fragments: the plates weigh 0.15-0.58 kg and reach the inlet plane
# with 100-310 J (wing_iced's 20,000 samples: 7595 hits, median 0.32 kg and 178 J), so
# - ice_throw, the 40 J / 100 g criterion of wind-turbine ice-throw risk studies, is met by every
#   fragment that enters: P(hit and ice_throw) = P(hit), a check rather than an answer;
# - damaging, >= 200 J and >= 400 g, an illustrative threshold for a fan's damage (no standard
#   gives one for this engine; replace it by your engine's): the heaviest, fastest fifth of the hits;
# - high_momentum, >= 15 kg m/s (= N s, the impulse brought to a stop), of the heaviest plates.
# The stop rule ends the run once the 95% Wilson half-width of P(hit and damaging) is below 0.005,
# judged every chunk (1251 samples) from 2000 samples on.
schema: 1
name: 6-DOF Monte Carlo with damage criteria, plates shed from the iced GLC-305 wing
units: us
model: 6dof
atmosphere:
  pressure_altitude: 0 ft
  temperature: 15 degC
flowfield:
  type: mesh
  file: data/wing_iced.vtu
  generate: {geometry: wing, section: glc305, ice: glaze, speed: 65.2 m/s, mesh: production}
  velocity: U
  outside: freestream
  freestream: [65.2 m/s, 0, 0]
gravity: [0, 0, -32.174]
fragment:
  shape: rectangular_plate
  length: 12 in
  breadth: 6 in
  thickness: 0.314 in
  density: 1.7793 slug/ft^3
aero:
  model: flat_plate_6dof
  damping: 0.0166 lbf*ft*s
release:
  position: [1.1093 ft, 0.2 ft, 2.5 ft]
  orientation: {euler: [145.62 deg, 0 deg, -90 deg]}
integration:
  # 5e-4 s, not the thesis' TINC = 1e-4 s: a convergence study on the first 2000 samples of this
  # campaign (dt 1e-4 / 2e-4 / 5e-4 s) moved the median crossing point by 1e-6 m and the 90th
  # percentile by 1.3e-4 m, and changed 1 of 2000 target hits (P = 0.3650 / 0.3650 / 0.3645, against
  # a 95% interval of +-0.021): the answer is converged and the campaign runs 4.3x faster.
  dt: 5e-4 s
  t_max: 2 s
stop:
  plane: {axis: x, at: 10.1093 ft}
  on_impact: true
targets:
  - name: engine_inlet
    circle: {center: [10.1093 ft, 1.5 ft, 2.0 ft], diameter: 1 ft}
    criteria:
      - {name: ice_throw, kinetic_energy: ">= 40 J", mass: ">= 100 g"}
      - {name: damaging, kinetic_energy: ">= 200 J", mass: ">= 400 g"}
      - {name: high_momentum, momentum: ">= 15 kg m/s"}
monte_carlo:
  samples: 20000
  seed: 1
  sampling: random
  vary:
    fragment.length:              {uniform: [0.7 ft, 1.3 ft]}
    fragment.breadth:             {uniform: [0.4 ft, 0.6 ft]}
    fragment.thickness:           {uniform: [0.02 ft, 0.03 ft]}
    release.orientation.euler[0]: {uniform: [125.62 deg, 165.62 deg]}
    release.orientation.euler[1]: {uniform: [-10 deg, 10 deg]}
    release.orientation.euler[2]: {uniform: [-100 deg, -80 deg]}
    aero.lift_factor:             {uniform: [0.9, 1.1]}
    aero.drag_factor:             {uniform: [0.9, 1.1]}
  damping_scaling: {reference_length: 1 ft, exponent: 2}
  stop_when: {target: engine_inlet, criterion: damaging, ci_halfwidth: 0.005, min_samples: 2000}
output:
  dir: out/wing_iced_damage
  trajectories: 20
  footprint_bins: [0.1 ft, 0.1 ft]
  plots: true

# A rare event on the headline campaign (cases/wing_iced.yaml, thesis 6.3.2 extended to Monte
# Carlo): the same plates, release and flowfield, with the engine inlet (1 ft in diameter on the
# stop plane) moved out to the edge of the footprint, 4.3 ft off the chord plane and 2.3 ft up
# the span, where the probability of entering it is about 1e-5 (wing_iced's footprint: median
# 1.73 ft, 99.9% below 3.49 ft off the chord plane). Plain Monte Carlo would need about 1.5
# million trajectories for a CoV of 0.27 there; subset simulation (Au & Beck 2001; docs/case_files.md
# "monte_carlo.method") gets it with 13,800-16,500: 3000 per level, p0 = 0.1, 5-6 levels.
# Six seeds (1-6) gave P = 8.1, 9.4, 9.4, 12.4, 10.8, 6.1 e-6 (mean 9.3e-6, observed CoV 0.24)
# with reported CoVs of 0.26-0.27: the spread matches the estimate. samples.csv holds every
# trajectory with its level, chain, step and limit state (the signed distance of its crossing
# point to the inlet); summary.json's counts and footprint are level 0's (3000 plain draws).
schema: 1
name: Rare inlet hits by subset simulation, plates shed from the iced GLC-305 wing (thesis 6.3.2)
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
    circle: {center: [10.1093 ft, 4.3 ft, 2.3 ft], diameter: 1 ft}
monte_carlo:
  seed: 1
  method: subset_simulation
  subset: {target: engine_inlet, p0: 0.1, samples_per_level: 3000}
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
output:
  dir: out/wing_iced_rare
  trajectories: 0
  footprint_bins: [0.1 ft, 0.1 ft]
  plots: true

// Minimal embedding of the icetraj kernel (docs/embedding_example.cpp, README "Library use").
// Built and run by ctest as `docs_embedding_example` so that it keeps compiling.
//
// The thesis 6.1.1 case without a case file: a 5.13 x 5.13 x 1.44 in square ice plate released
// 0.3 ft ahead of and 0.4 ft above a wing leading edge into a uniform 220 kt stream at 15000 ft,
// -9 degC, damping 0.0166 lbf ft s, 3-DOF, integrated with RK4 (dt 1e-4 s) to the plane 15 ft
// downstream. The kernel works in SI; this file converts the thesis' US units itself.
// Exits 0 when the plate crosses the plane (it prints where; cf. cases/uniform_2d_square.yaml).
#include <cstdint>
#include <cstdio>
#include <string>

#include "kernel/atmosphere.hpp"
#include "kernel/batch.hpp"
#include "kernel/flowfield.hpp"
#include "kernel/integrator.hpp"
#include "kernel/mass_properties.hpp"

namespace ik = icetraj::kernel;

int main() {
  constexpr double ft = 0.3048, in = 0.0254, kt = 1852.0 / 3600.0, deg = 3.14159265358979323846 / 180.0;

  // Air moves along +x in the airplane frame (thesis section 6.1 axes).
  const ik::UniformFlow flow({220 * kt, 0, 0});

  ik::IntegratorConfig cfg;
  cfg.model = ik::Model::Dof3;
  cfg.aero = ik::AeroModel::FlatPlateEmpirical;  // eqs 3.58-3.63
  cfg.dt = 1e-4;                                 // s
  cfg.t_max = 5.0;                               // s
  cfg.gravity = {0, -32.174 * ft, 0};            // m/s^2
  cfg.air_density = ik::isaAtmosphere(15000 * ft, 273.15 - 9.0).density;  // kg/m^3
  cfg.stop_plane = ik::StopPlane{{15 * ft, 0, 0}, {1, 0, 0}};
  const ik::Integrator integrator(cfg, flow);  // flow must outlive it

  // The fragment: mass properties of the shape (thesis section 3.3), ice of 1.7793 slug/ft^3.
  const double rho_ice = 1.7793 * 14.59390293720636 / (ft * ft * ft);  // kg/m^3
  const ik::MassProperties mp = ik::squarePlate(5.13 * in, 1.44 * in, rho_ice);
  ik::FragmentParams p;
  p.mass = mp.mass;
  p.inertia = mp.inertia;  // 3-DOF uses inertia[1][1]
  p.area = mp.reference_area;
  p.chord = mp.reference_length;
  const double cdamp = 0.0166 * 4.4482216152605 * ft;  // lbf ft s -> N m s
  p.damping = {cdamp, cdamp, cdamp};

  ik::FragmentState s;
  s.position = {-0.3 * ft, 0.4 * ft, 0};
  s.delta = 145.63 * deg;  // orientation, from +x toward +y

  // A batch of one lane; a Monte Carlo fills many lanes (one fragment each) and steps them together.
  ik::ParticleBatch batch(ik::Model::Dof3, 1);
  batch.set(0, s, p);
  const std::int64_t steps = integrator.run(batch);

  const ik::LaneEvent& ev = batch.event(0);
  std::printf("%s after %lld steps: t = %.4f s, x = %.3f ft, y = %.3f ft\n",
              std::string(ik::toString(batch.status(0))).c_str(), static_cast<long long>(steps), ev.t,
              ev.state.position[0] / ft, ev.state.position[1] / ft);
  return batch.status(0) == ik::Status::Crossed ? 0 : 1;
}

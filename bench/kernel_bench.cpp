// Kernel microbenchmarks: ns per particle-step (one RK4 step of one fragment) for the 3-, 4- and
// 6-DOF models in uniform flow, one thread, batch sizes 1, 64, 4096 (issue: kernel).
// Lanes are re-armed when they finish so that every step integrates full batches.
#include <benchmark/benchmark.h>

#include <cmath>

#include "kernel/batch.hpp"
#include "kernel/flowfield.hpp"
#include "kernel/integrator.hpp"
#include "kernel/mass_properties.hpp"
#include "kernel/rotation.hpp"

namespace ik = icetraj::kernel;

namespace {

constexpr double kFt = 0.3048;

ik::FragmentParams plate(bool six) {
  const double rho = 917.0;
  const ik::MassProperties mp = six ? ik::rectangularPlate(12 * 0.0254, 6 * 0.0254, 0.314 * 0.0254, rho)
                                    : ik::squarePlate(5.13 * 0.0254, 1.44 * 0.0254, rho);
  ik::FragmentParams p;
  p.mass = mp.mass;
  p.inertia = mp.inertia;
  p.area = mp.reference_area;
  p.chord = mp.reference_length;
  p.damping = {0.0225, 0.0225, 0.0225};
  return p;
}

void arm(ik::ParticleBatch& b, std::size_t i, ik::Model m, bool six) {
  ik::FragmentState s;
  s.position = {-0.3 * kFt, 0.4 * kFt, 0};
  const double d = 0.3 + 1.3 * double(i % 97) / 97.0;  // spread orientations
  if (m == ik::Model::Dof6) s.q = ik::quatFromEuler(d, 0.2, -1.4);
  else s.delta = d;
  b.set(i, s, plate(six));
}

void runModel(benchmark::State& st, ik::Model m, ik::AeroModel aero) {
  const std::size_t n = static_cast<std::size_t>(st.range(0));
  ik::UniformFlow flow({113.18, 0, 0});
  ik::IntegratorConfig cfg;
  cfg.model = m;
  cfg.aero = aero;
  cfg.air_density = 0.754;
  cfg.gravity = {0, -9.80665, 0};
  cfg.t_max = 1.0;
  cfg.stop_plane = ik::StopPlane{{15 * kFt, 0, 0}, {1, 0, 0}};
  ik::Integrator integ(cfg, flow);
  ik::ParticleBatch b(m, n);
  const bool six = m == ik::Model::Dof6;
  for (std::size_t i = 0; i < n; ++i) arm(b, i, m, six);
  std::int64_t steps = 0;
  for (auto _ : st) {
    integ.step(b);
    steps += static_cast<std::int64_t>(n);
    for (std::size_t i = 0; i < n; ++i)
      if (b.status(i) != ik::Status::Active) arm(b, i, m, six);
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(steps);
  st.counters["ns_per_particle_step"] =
      benchmark::Counter(double(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  st.counters["ns_per_particle_step"] = benchmark::Counter(double(steps) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Step3DofFlatPlate(benchmark::State& st) { runModel(st, ik::Model::Dof3, ik::AeroModel::FlatPlateEmpirical); }
void BM_Step4DofFlatPlate(benchmark::State& st) { runModel(st, ik::Model::Dof4, ik::AeroModel::FlatPlateEmpirical); }
void BM_Step6DofFlatPlate6(benchmark::State& st) { runModel(st, ik::Model::Dof6, ik::AeroModel::FlatPlate6Dof); }

}  // namespace

BENCHMARK(BM_Step3DofFlatPlate)->Arg(1)->Arg(64)->Arg(4096);
BENCHMARK(BM_Step4DofFlatPlate)->Arg(1)->Arg(64)->Arg(4096);
BENCHMARK(BM_Step6DofFlatPlate6)->Arg(1)->Arg(64)->Arg(4096);
BENCHMARK_MAIN();

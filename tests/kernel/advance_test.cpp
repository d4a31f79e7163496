// Integrator::advance: whole steps to a host's time, lanes of different times, and the same bits
// whether a host advances in its own steps or in one call (kernel/integrator.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "kernel/integrator.hpp"
#include "kernel/rotation.hpp"

namespace icetraj::kernel {
namespace {

/// Bitwise equality of two doubles (NaN equal to itself).
bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Every state column, time, status and event of two batches, bit for bit.
void expectSameBits(const ParticleBatch& a, const ParticleBatch& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int c = 0; c < col::kCount; ++c)
      EXPECT_TRUE(same(a.state(c)[i], b.state(c)[i])) << "lane " << i << " column " << c << ": " << a.state(c)[i]
                                                      << " vs " << b.state(c)[i];
    EXPECT_TRUE(same(a.time()[i], b.time()[i])) << "lane " << i;
    EXPECT_EQ(a.status(i), b.status(i)) << "lane " << i;
    EXPECT_TRUE(same(a.event(i).t, b.event(i).t)) << "lane " << i;
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(same(a.event(i).state.position[k], b.event(i).state.position[k]));
  }
}

/// Plate i of a set of tumbling plates of several sizes and spins (discontinuity locking at the
/// curves' jumps, a stop plane crossing and t_max).
void plate(std::size_t i, FragmentState& s, FragmentParams& p) {
  s = FragmentState{};
  s.velocity = {2.0 + 0.3 * double(i), 0.5, 0.2};
  s.delta = 0.2 * double(i);
  s.delta_rate = 3.0 - double(i);
  s.q = quatFromEuler(0.1 * double(i), 0.3, -0.2);
  s.body_rates = {4.0, -2.0 + double(i), 1.0};
  p = FragmentParams{};
  p.mass = 0.02 + 0.004 * double(i);
  p.inertia = {{{2e-6, 0, 0}, {0, 1.5e-6, 0}, {0, 0, 3.4e-6}}};
  p.area = 0.004;
  p.chord = 0.06;
  p.damping = {1e-6, 1e-6, 1e-6};
}

/// Plates first, first + 1, ... with lane i started at time t0[i].
ParticleBatch tumblingPlates(Model model, const std::vector<double>& t0, std::size_t first = 0) {
  ParticleBatch b(model, t0.size());
  for (std::size_t i = 0; i < t0.size(); ++i) {
    FragmentState s;
    FragmentParams p;
    plate(first + i, s, p);
    if (model == Model::Dof3) s.velocity[2] = 0;
    b.set(i, s, p, t0[i]);
  }
  return b;
}

IntegratorConfig plateConfig(Model model) {
  IntegratorConfig cfg;
  cfg.model = model;
  cfg.aero = model == Model::Dof6 ? AeroModel::FlatPlate6Dof : AeroModel::FlatPlateEmpirical;
  cfg.dt = 1e-4;
  cfg.t_max = 0.25;
  cfg.stop_plane = StopPlane{{3.77, 0, 0}, {1, 0, 0}};  // (crossed by some plates before 0.2 s)
  return cfg;
}

TEST(Advance, AWholeNumberOfStepsAheadGivesThatManySteps) {
  UniformFlow air({60, 0, 0});
  const IntegratorConfig cfg = plateConfig(Model::Dof3);
  Integrator integ(cfg, air);
  ParticleBatch b = tumblingPlates(Model::Dof3, {0, 0, 0, 0});
  // t after 10 steps of 1e-4 is not 10 * 1e-4 in floating point: the slack takes the difference
  EXPECT_EQ(integ.advance(b, 10 * 1e-4), 10);
  EXPECT_EQ(integ.advance(b, 10 * 1e-4), 0);   // nothing is due
  EXPECT_EQ(integ.advance(b, 10.5 * 1e-4), 0);  // half a step: not due either
  EXPECT_EQ(integ.advance(b, 20 * 1e-4), 10);
  EXPECT_NEAR(b.time()[0], 20e-4, 1e-15);
}

TEST(Advance, HostStepsGiveTheBitsOfOneCall) {
  UniformFlow air({60, 0, 0});
  for (Model model : {Model::Dof3, Model::Dof4, Model::Dof6}) {
    const IntegratorConfig cfg = plateConfig(model);
    Integrator integ(cfg, air);
    const std::vector<double> t0(9, 0.0);
    ParticleBatch once = tumblingPlates(model, t0), stepped = tumblingPlates(model, t0);
    integ.advance(once, 0.2);
    // host steps of 7 dt, and steps that are no multiple of dt, ending at 0.2
    double t = 0;
    for (int k = 0; t < 0.2; ++k) {
      t = std::min(0.2, t + (k % 2 ? 7e-4 : 3.3e-4));
      integ.advance(stepped, t);
    }
    expectSameBits(once, stepped);
    EXPECT_GT(once.activeCount(), 0u) << toString(model);    // some fly on,
    EXPECT_LT(once.activeCount(), once.size()) << toString(model); // some crossed the plane
  }
}

TEST(Advance, LanesOfDifferentTimesEachCatchUp) {
  UniformFlow air({60, 0, 0});
  for (Model model : {Model::Dof3, Model::Dof6}) {
    const IntegratorConfig cfg = plateConfig(model);
    Integrator integ(cfg, air);
    const std::vector<double> t0 = {0.0, 0.013, 0.0005, 0.1, 0.0, 0.02, 0.0007, 0.05};
    ParticleBatch once = tumblingPlates(model, t0), stepped = tumblingPlates(model, t0);
    integ.advance(once, 0.12);
    for (double t = 0.005; t < 0.12 + 1e-12; t += 0.005) integ.advance(stepped, std::min(t, 0.12));
    expectSameBits(once, stepped);
    // and each lane as it flies alone, from its own time
    for (std::size_t i = 0; i < t0.size(); ++i) {
      ParticleBatch alone = tumblingPlates(model, {t0[i]}, i);
      integ.advance(alone, 0.12);
      for (int c = 0; c < col::kCount; ++c)
        EXPECT_TRUE(same(alone.state(c)[0], once.state(c)[i])) << toString(model) << " lane " << i << " column " << c;
      EXPECT_EQ(alone.status(0), once.status(i));
    }
    for (std::size_t i = 0; i < t0.size(); ++i) {
      if (once.status(i) == Status::Active) {
        EXPECT_GT(once.time()[i] + cfg.dt, 0.12) << "lane " << i;
      }
    }
  }
}

// Lanes one or two steps apart, advanced by host steps of a few dt: at every host step some lanes
// wait while the others catch up, also right after a switch of their plate's curves (the chatter
// window must count the lane's own steps, not the batch's).
TEST(Advance, LanesThatWaitRightAfterASwitchFlyAsIfAlone) {
  UniformFlow air({60, 0, 0});
  for (Model model : {Model::Dof3, Model::Dof4}) {
    const IntegratorConfig cfg = plateConfig(model);
    Integrator integ(cfg, air);
    std::vector<double> t0(40);
    for (std::size_t i = 0; i < t0.size(); ++i) t0[i] = double(i % 3) * 1e-4;
    ParticleBatch stepped = tumblingPlates(model, t0);
    for (int k = 1; k <= 400; ++k) integ.advance(stepped, k * 3.1e-4);
    for (std::size_t i = 0; i < t0.size(); ++i) {
      ParticleBatch alone = tumblingPlates(model, {t0[i]}, i);
      integ.advance(alone, 400 * 3.1e-4);
      for (int c = 0; c < col::kCount; ++c)
        ASSERT_TRUE(same(alone.state(c)[0], stepped.state(c)[i])) << toString(model) << " lane " << i << " column " << c;
    }
  }
}

// Plates falling flat in still air chatter about the broadside jump of Cm at 90 deg (a switch
// every step or so, held locked): lanes that wait several steps between two switches must not
// count the waiting as their own steps.
TEST(Advance, AChatteringLaneThatWaitsKeepsItsLockedSteps) {
  UniformFlow still({0, 0, 0});
  IntegratorConfig cfg = plateConfig(Model::Dof3);
  cfg.stop_plane.reset();
  Integrator integ(cfg, still);
  auto fallingFlat = [](std::size_t i, double t0, ParticleBatch& b, std::size_t lane) {
    FragmentState s;
    FragmentParams p;
    plate(i, s, p);
    s.velocity = {0.05 * double(i), -4.0, 0};
    s.delta = 1e-3 * double(i);
    s.delta_rate = 0;
    b.set(lane, s, p, t0);
  };
  const std::size_t n = 12;
  ParticleBatch stepped(Model::Dof3, n);
  for (std::size_t i = 0; i < n; ++i) fallingFlat(i, i % 2 ? 20.5e-4 : 0.0, stepped, i);
  for (int k = 1; k <= 200; ++k) integ.advance(stepped, k * 2.9e-3);
  for (std::size_t i = 0; i < n; ++i) {
    ParticleBatch alone(Model::Dof3, 1);
    fallingFlat(i, i % 2 ? 20.5e-4 : 0.0, alone, 0);
    integ.advance(alone, 200 * 2.9e-3);
    for (int c = 0; c < col::kCount; ++c)
      ASSERT_TRUE(same(alone.state(c)[0], stepped.state(c)[i])) << "lane " << i << " column " << c;
  }
}

TEST(Advance, ToTheEndOfTimeEqualsRun) {
  UniformFlow air({60, 0, 0});
  const IntegratorConfig cfg = plateConfig(Model::Dof4);
  Integrator integ(cfg, air);
  const std::vector<double> t0(5, 0.0);
  ParticleBatch a = tumblingPlates(Model::Dof4, t0), b = tumblingPlates(Model::Dof4, t0);
  const std::int64_t steps = integ.run(a);
  EXPECT_EQ(integ.advance(b, INFINITY), steps);
  expectSameBits(a, b);
  EXPECT_EQ(b.activeCount(), 0u);
}

TEST(Advance, RefusesANaNTime) {
  UniformFlow air({0, 0, 0});
  Integrator integ(plateConfig(Model::Dof3), air);
  ParticleBatch b = tumblingPlates(Model::Dof3, {0});
  EXPECT_THROW(integ.advance(b, NAN), InputError);
}

}  // namespace
}  // namespace icetraj::kernel

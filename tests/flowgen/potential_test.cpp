// The potential-flow solver (flowgen/potential.hpp) against exact solutions: linear potentials on
// every cell type (patch tests), the cylinder and the sphere in a concentric far field (refinement
// studies), a Karman-Trefftz airfoil (exact circulation from the conformal map), and the NACA
// 23012 against thin-airfoil theory and an independent panel method (panel_method.hpp).
#include "flowgen/potential.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "flowgen/meshing.hpp"
#include "kernel/error.hpp"
#include "mesh/block_mesh.hpp"
#include "tests/flowgen/panel_method.hpp"

namespace icetraj::flowgen {
namespace {

constexpr double kPi = std::numbers::pi;

struct ErrorNorms {
  double rms = 0, max = 0;
  std::size_t nodes = 0;
};

double nodeRadius(const mesh::RawMesh& m, std::size_t i) {
  return std::sqrt(m.points[3 * i] * m.points[3 * i] + m.points[3 * i + 1] * m.points[3 * i + 1] +
                   m.points[3 * i + 2] * m.points[3 * i + 2]);
}

/// Velocity error at the nodes with radius <= r_max against exact(x, v).
/// Nodes that some cell uses (a mesh may carry others: geometry points, duplicates).
std::vector<char> usedNodes(const mesh::RawMesh& m) {
  std::vector<char> used(m.nodeCountTotal(), 0);
  for (std::int64_t id : m.connectivity) used[id] = 1;
  return used;
}

template <class Exact>
ErrorNorms velocityError(const mesh::RawMesh& m, const PotentialResult& r, double r_max, Exact&& exact) {
  ErrorNorms e;
  double sum = 0;
  const std::vector<char> used = usedNodes(m);
  for (std::size_t i = 0; i < m.nodeCountTotal(); ++i) {
    if (!used[i] || nodeRadius(m, i) > r_max) continue;
    double v[3];
    exact(&m.points[3 * i], v);
    const double d = std::hypot(r.velocity[3 * i] - v[0], r.velocity[3 * i + 1] - v[1], r.velocity[3 * i + 2] - v[2]);
    sum += d * d;
    e.max = std::max(e.max, d);
    ++e.nodes;
  }
  e.rms = std::sqrt(sum / static_cast<double>(e.nodes));
  return e;
}

double maxSpeedOn(const mesh::RawMesh& m, const PotentialResult& r, const char* boundary) {
  double best = 0;
  for (const mesh::BoundarySet& b : m.boundaries)
    if (b.name == boundary)
      for (std::int64_t id : b.connectivity)
        best = std::max(best, std::hypot(r.velocity[3 * id], r.velocity[3 * id + 1], r.velocity[3 * id + 2]));
  return best;
}

double order(double e_coarse, double e_fine, double h_ratio) { return std::log(e_coarse / e_fine) / std::log(h_ratio); }

// ---- patch tests: a linear potential is reproduced exactly on every cell type -------------------

/// Flips the orientation of every other cell (triangles, quads, tetrahedra only).
void flipEveryOtherCell(mesh::RawMesh& m) {
  for (std::size_t c = 0; c < m.cellCount(); c += 2) {
    std::int64_t* id = m.connectivity.data() + m.offsets[c];
    if (m.types[c] == mesh::CellType::Triangle || m.types[c] == mesh::CellType::Tetra) std::swap(id[1], id[2]);
    if (m.types[c] == mesh::CellType::Quad) std::swap(id[1], id[3]);
  }
}

void expectUniform(const PotentialResult& r, const kernel::Vec3& U, double tol) {
  double worst = 0;
  for (std::size_t i = 0; i < r.velocity.size(); ++i) worst = std::max(worst, std::fabs(r.velocity[i] - U[i % 3]));
  EXPECT_LT(worst, tol);
}

TEST(PotentialPatch, UniformFlowOnMixedPlanarMesh) {
  mesh::RawMesh m = mesh::planarMesh(12, 9, {0, 0, 0}, {2, 1, 0}, 0.2, 7);
  flipEveryOtherCell(m);
  PotentialOptions o;
  o.freestream = {2.0, 0.0, 0.0};  // parallel to the wall y = 0: dphi/dn = 0 holds exactly
  const PotentialResult r = solvePotential(m, o);
  EXPECT_LT(r.residual, 1e-12);
  expectUniform(r, o.freestream, 1e-10);
  EXPECT_FALSE(r.lifting);
}

TEST(PotentialPatch, UniformFlowOnEveryCellType3D) {
  for (mesh::BlockMix mix : {mesh::BlockMix::Hexahedra, mesh::BlockMix::Pyramids, mesh::BlockMix::Wedges,
                             mesh::BlockMix::Tetrahedra, mesh::BlockMix::Mixed}) {
    mesh::BlockSpec spec;
    spec.nx = spec.ny = spec.nz = 4;
    spec.mix = mix;
    spec.jitter = 0.15;
    mesh::RawMesh m = mesh::blockMesh(spec);
    flipEveryOtherCell(m);
    PotentialOptions o;
    o.freestream = {1.0, -0.5, 0.0};  // parallel to the wall z = 0
    const PotentialResult r = solvePotential(m, o);
    SCOPED_TRACE(static_cast<int>(mix));
    EXPECT_LT(r.residual, 1e-12);
    expectUniform(r, o.freestream, 1e-9);
  }
}

// ---- cylinder and sphere ----------------------------------------------------------------------

// Exact flow in the annulus a < r < R with phi = U x on r = R and dphi/dn = 0 on r = a:
// phi = A U x (1 + a^2 / r^2), A = 1 / (1 + a^2 / R^2) (A -> 1: the unbounded cylinder).
void cylinderVelocity(double a, double R, const double* x, double* v) {
  const double A = 1 / (1 + a * a / (R * R));
  const double r2 = x[0] * x[0] + x[1] * x[1], a2 = a * a;
  v[0] = A * (1 + a2 / r2 - 2 * a2 * x[0] * x[0] / (r2 * r2));
  v[1] = A * (-2 * a2 * x[0] * x[1] / (r2 * r2));
  v[2] = 0;
}

// Exact flow between spheres: phi = A U x (1 + a^3 / (2 r^3)), A = 1 / (1 + a^3 / (2 R^3)).
void sphereVelocity(double a, double R, const double* x, double* v) {
  const double a3 = a * a * a;
  const double A = 1 / (1 + a3 / (2 * R * R * R));
  const double r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2], r5 = r2 * r2 * std::sqrt(r2);
  for (int k = 0; k < 3; ++k)
    v[k] = A * ((k == 0 ? 1 + a3 / (2 * r2 * std::sqrt(r2)) : 0.0) - 1.5 * a3 * x[0] * x[k] / r5);
}

TEST(PotentialCylinder, ConvergesToTheExactFlow) {
  const double a = 1, R = 20;
  const double h[3] = {0.1, 0.05, 0.025};
  ErrorNorms err[3];
  double vmax[3];
  for (int l = 0; l < 3; ++l) {
    const mesh::RawMesh m = meshCylinder(a, R, h[l], 40 * h[l]);
    const PotentialResult r = solvePotential(m, PotentialOptions{});
    err[l] = velocityError(m, r, 3 * a, [&](const double* x, double* v) { cylinderVelocity(a, R, x, v); });
    vmax[l] = maxSpeedOn(m, r, kWall);
    const std::vector<char> used = usedNodes(m);
    std::printf(
        "cylinder h_wall %.4f: %zu nodes (%td in cells), %lld unknowns, nnz(L) %lld, %.3f s; |dv| rms %.3e max %.3e (r "
        "<= 3a); "
        "max wall speed %.4f\n",
        h[l], m.nodeCountTotal(), std::count(used.begin(), used.end(), 1), r.unknowns, r.nonzeros_factor, r.wall_time_s,
        err[l].rms, err[l].max, vmax[l]);
    EXPECT_LT(r.residual, 1e-10);
  }
  const double p_rms = order(err[1].rms, err[2].rms, 2), p_max = order(err[1].max, err[2].max, 2);
  std::printf("cylinder orders (finest pair): rms %.2f, max %.2f; coarse pair rms %.2f\n", p_rms, p_max,
              order(err[0].rms, err[1].rms, 2));
  EXPECT_GT(p_rms, 1.4);
  EXPECT_GT(p_max, 0.8);
  EXPECT_NEAR(vmax[2], 2.0, 0.04);
}

TEST(PotentialSphere, ConvergesToTheExactFlow) {
  const double a = 1, R = 8;
  const double h[3] = {0.4, 0.2, 0.1};
  ErrorNorms err[3];
  double vmax[3];
  for (int l = 0; l < 3; ++l) {
    const mesh::RawMesh m = meshSphere(a, R, h[l], 8 * h[l]);
    const PotentialResult r = solvePotential(m, PotentialOptions{});
    err[l] = velocityError(m, r, 2.5 * a, [&](const double* x, double* v) { sphereVelocity(a, R, x, v); });
    vmax[l] = maxSpeedOn(m, r, kWall);
    std::printf(
        "sphere h_wall %.3f: %zu nodes, %zu cells, %lld unknowns, nnz(L) %lld, %.3f s; |dv| rms %.3e max %.3e "
        "(r <= 2.5a); max wall speed %.4f\n",
        h[l], m.nodeCountTotal(), m.cellCount(), r.unknowns, r.nonzeros_factor, r.wall_time_s, err[l].rms, err[l].max,
        vmax[l]);
    EXPECT_LT(r.residual, 1e-10);
  }
  const double p_rms = order(err[1].rms, err[2].rms, 2), p_max = order(err[1].max, err[2].max, 2);
  std::printf("sphere orders (finest pair): rms %.2f, max %.2f; coarse pair rms %.2f\n", p_rms, p_max,
              order(err[0].rms, err[1].rms, 2));
  EXPECT_GT(p_rms, 1.0);
  EXPECT_NEAR(vmax[2], 1.5, 0.05);
}

// ---- lift: Karman-Trefftz airfoil ---------------------------------------------------------------

double exactKarmanTrefftzCirculation(const KarmanTrefftzSpec& s, double alpha) {
  const double a = s.b * std::hypot(1 + s.centre_x, s.centre_y);
  const double beta = std::atan2(s.centre_y, 1 + s.centre_x);
  return 4 * kPi * a * std::sin(alpha + beta);
}

TEST(PotentialKutta, KarmanTrefftzCirculationIsExact) {
  KarmanTrefftzSpec spec;
  const double alpha = 4 * kPi / 180;
  const double exact = exactKarmanTrefftzCirculation(spec, alpha);
  const double h[3] = {0.04, 0.02, 0.01};
  double gamma[3];
  for (int l = 0; l < 3; ++l) {
    spec.h_wall = h[l];
    spec.h_far = 50 * h[l];
    const mesh::RawMesh m = meshKarmanTrefftz(spec);
    PotentialOptions o;
    o.freestream = {std::cos(alpha), std::sin(alpha), 0};
    const PotentialResult r = solvePotential(m, o);
    gamma[l] = r.circulation;
    std::printf("Karman-Trefftz h_wall %.4f: %zu nodes, Gamma %.5f (exact %.5f, error %+.2f%%), %.3f s\n", h[l],
                m.nodeCountTotal(), r.circulation, exact, 100 * (r.circulation / exact - 1), r.wall_time_s);
    EXPECT_TRUE(r.lifting);
  }
  std::printf("Karman-Trefftz circulation order %.2f (finest pair)\n",
              order(std::fabs(gamma[1] - exact), std::fabs(gamma[2] - exact), 2));
  EXPECT_NEAR(gamma[2] / exact, 1.0, 0.01);
  EXPECT_LT(std::fabs(gamma[2] - exact), std::fabs(gamma[1] - exact));
}

// The panel method on the same contour gets the exact circulation too (checks the check).
TEST(PotentialKutta, PanelMethodMatchesKarmanTrefftz) {
  KarmanTrefftzSpec spec;
  const double alpha = 4 * kPi / 180;
  const Section contour = karmanTrefftzContour(spec);
  const testing::PanelSolution p = testing::hessSmith(contour.points, alpha, 1.0);
  const double exact = exactKarmanTrefftzCirculation(spec, alpha);
  std::printf("Hess-Smith on Karman-Trefftz (%zu panels): Gamma %.5f, exact %.5f (%+.2f%%)\n", contour.points.size(),
              p.circulation, exact, 100 * (p.circulation / exact - 1));
  EXPECT_NEAR(p.circulation / exact, 1.0, 0.01);
}

// The far-field condition with the vortex term: moving the far field from 10 to 40 chords at the
// same wall resolution changes Gamma by the neglected doublet term only.
TEST(PotentialKutta, FarFieldDistanceBarelyMatters) {
  KarmanTrefftzSpec spec;
  spec.h_wall = 0.02;
  const double alpha = 4 * kPi / 180;
  PotentialOptions o;
  o.freestream = {std::cos(alpha), std::sin(alpha), 0};
  double gamma[2];
  const double radius[2] = {10, 40};
  for (int k = 0; k < 2; ++k) {
    spec.farfield_radius = radius[k];
    spec.h_far = 0.1 * radius[k];
    gamma[k] = solvePotential(meshKarmanTrefftz(spec), o).circulation;
  }
  std::printf("Karman-Trefftz Gamma with the far field at 10 / 40 chords: %.5f / %.5f (%+.3f%%)\n", gamma[0], gamma[1],
              100 * (gamma[0] / gamma[1] - 1));
  EXPECT_NEAR(gamma[0] / gamma[1], 1.0, 0.005);
}

// ---- lift in 3D: the wake sheet, checked on an extruded 2D mesh ---------------------------------

/// The 2D mesh extruded along z into `layers` layers (triangles -> wedges, quads -> hexahedra, each
/// 2D boundary set -> quads of the same name), between "symmetry" planes z = 0 and z = depth.
mesh::RawMesh extrude(const mesh::RawMesh& m2, int layers, double depth) {
  mesh::RawMesh m;
  m.source = m2.source + " extruded";
  m.dimension = 3;
  const auto n2 = static_cast<std::int64_t>(m2.nodeCountTotal());
  for (int l = 0; l <= layers; ++l)
    for (std::int64_t i = 0; i < n2; ++i)
      m.points.insert(m.points.end(), {m2.points[3 * i], m2.points[3 * i + 1], depth * l / layers});
  auto id = [&](std::int64_t node, int l) { return l * n2 + node; };
  mesh::BoundarySet symmetry;
  symmetry.name = kSymmetry;
  for (std::size_t c = 0; c < m2.cellCount(); ++c) {
    const std::int64_t* v = m2.connectivity.data() + m2.offsets[c];
    const int n = static_cast<int>(m2.offsets[c + 1] - m2.offsets[c]);
    for (int l = 0; l < layers; ++l) {
      m.types.push_back(n == 3 ? mesh::CellType::Wedge : mesh::CellType::Hexahedron);
      for (int k = 0; k < n; ++k) m.connectivity.push_back(id(v[k], l));
      for (int k = 0; k < n; ++k) m.connectivity.push_back(id(v[k], l + 1));
      m.offsets.push_back(static_cast<std::int64_t>(m.connectivity.size()));
    }
    for (int l : {0, layers}) {
      symmetry.types.push_back(n == 3 ? mesh::CellType::Triangle : mesh::CellType::Quad);
      for (int k = 0; k < n; ++k) symmetry.connectivity.push_back(id(v[k], l));
      symmetry.offsets.push_back(static_cast<std::int64_t>(symmetry.connectivity.size()));
    }
  }
  for (const mesh::BoundarySet& b2 : m2.boundaries) {
    mesh::BoundarySet b;
    b.name = b2.name;
    for (std::size_t f = 0; f < b2.types.size(); ++f) {
      const std::int64_t a = b2.connectivity[b2.offsets[f]], e = b2.connectivity[b2.offsets[f] + 1];
      for (int l = 0; l < layers; ++l) {
        b.types.push_back(mesh::CellType::Quad);
        b.connectivity.insert(b.connectivity.end(), {id(a, l), id(e, l), id(e, l + 1), id(a, l + 1)});
        b.offsets.push_back(static_cast<std::int64_t>(b.connectivity.size()));
      }
    }
    m.boundaries.push_back(std::move(b));
  }
  m.boundaries.push_back(std::move(symmetry));
  return m;
}

// A z-invariant flow: every spanwise station of the 3D sheet must get the 2D circulation (the 2D
// solve with the same plain far field, which 3D uses).
TEST(PotentialKutta3D, ExtrudedAirfoilGivesTheTwoDimensionalCirculation) {
  KarmanTrefftzSpec spec;
  spec.h_wall = 0.04;
  spec.h_far = 2;
  const mesh::RawMesh m2 = meshKarmanTrefftz(spec);
  const double alpha = 4 * kPi / 180;
  PotentialOptions o;
  o.freestream = {std::cos(alpha), std::sin(alpha), 0};
  o.farfield_vortex = false;
  o.reference_span = 0.5;
  const PotentialResult r2 = solvePotential(m2, o);
  const mesh::RawMesh m3 = extrude(m2, 4, o.reference_span);
  const PotentialResult r3 = solvePotential(m3, o);
  std::printf("extruded Karman-Trefftz: 2D Gamma %.6f (plain far field); 3D stations:", r2.circulation);
  for (double g : r3.span_circulation) std::printf(" %.6f", g);
  std::printf("; CL 2D %.5f, 3D %.5f; %lld unknowns, %.2f s\n", r2.lift_coefficient, r3.lift_coefficient, r3.unknowns,
              r3.wall_time_s);
  EXPECT_TRUE(r3.lifting);
  ASSERT_EQ(r3.span_circulation.size(), 5u);
  for (double g : r3.span_circulation) EXPECT_NEAR(g / r2.circulation, 1.0, 1e-6);
  EXPECT_NEAR(r3.lift_coefficient / r2.lift_coefficient, 1.0, 1e-6);
}

/// Point-in-polygon (even-odd rule).
bool insideContour(const std::vector<Point2>& poly, double x, double y) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i][1] > y) != (poly[j][1] > y) &&
        x < poly[j][0] + (poly[i][0] - poly[j][0]) * (y - poly[j][1]) / (poly[i][1] - poly[j][1]))
      in = !in;
  return in;
}

/**
 * A rectangular wing from a 2D mesh that also fills the section (fill_inside): layers between the
 * z levels; the fluid is the outside cells everywhere plus the section's cells above the tip
 * z[tip]. Sets: "wall" (the section surface below the tip and the flat tip cap), "wake" (the 2D
 * cut extruded up to the tip: a sheet with a free edge behind the tip), "symmetry" (z = 0) and
 * "farfield" (the 2D far field extruded, and the top z = z.back()).
 */
mesh::RawMesh extrudeWing(const mesh::RawMesh& m2, const std::vector<Point2>& section, const std::vector<double>& z,
                          int tip) {
  mesh::RawMesh m;
  m.source = m2.source + " as a wing";
  m.dimension = 3;
  const int layers = static_cast<int>(z.size()) - 1;
  const auto n2 = static_cast<std::int64_t>(m2.nodeCountTotal());
  for (double zl : z)
    for (std::int64_t i = 0; i < n2; ++i) m.points.insert(m.points.end(), {m2.points[3 * i], m2.points[3 * i + 1], zl});
  auto id = [&](std::int64_t node, int l) { return l * n2 + node; };
  mesh::BoundarySet wall, wake, symmetry, far;
  wall.name = kWall, wake.name = kWake, symmetry.name = kSymmetry, far.name = kFarfield;
  auto addFace = [&](mesh::BoundarySet& b, std::initializer_list<std::int64_t> ids) {
    b.types.push_back(ids.size() == 3 ? mesh::CellType::Triangle : mesh::CellType::Quad);
    b.connectivity.insert(b.connectivity.end(), ids);
    b.offsets.push_back(static_cast<std::int64_t>(b.connectivity.size()));
  };
  for (std::size_t c = 0; c < m2.cellCount(); ++c) {
    const std::int64_t* v = m2.connectivity.data() + m2.offsets[c];
    if (m2.offsets[c + 1] - m2.offsets[c] != 3) throw std::runtime_error("extrudeWing: triangles only");
    double cx = 0, cy = 0;
    for (int k = 0; k < 3; ++k) cx += m2.points[3 * v[k]] / 3, cy += m2.points[3 * v[k] + 1] / 3;
    const bool inside = insideContour(section, cx, cy);
    for (int l = inside ? tip : 0; l < layers; ++l) {
      m.types.push_back(mesh::CellType::Wedge);
      for (int k = 0; k < 3; ++k) m.connectivity.push_back(id(v[k], l));
      for (int k = 0; k < 3; ++k) m.connectivity.push_back(id(v[k], l + 1));
      m.offsets.push_back(static_cast<std::int64_t>(m.connectivity.size()));
    }
    if (inside)
      addFace(wall, {id(v[0], tip), id(v[1], tip), id(v[2], tip)});
    else
      addFace(symmetry, {id(v[0], 0), id(v[1], 0), id(v[2], 0)});
    addFace(far, {id(v[0], layers), id(v[1], layers), id(v[2], layers)});
  }
  for (const mesh::BoundarySet& b2 : m2.boundaries) {
    mesh::BoundarySet* to = b2.name == kWall ? &wall : b2.name == kWake ? &wake : b2.name == kFarfield ? &far : nullptr;
    if (!to) continue;
    const int top = b2.name == kFarfield ? layers : tip;
    for (std::size_t f = 0; f < b2.types.size(); ++f) {
      const std::int64_t a = b2.connectivity[b2.offsets[f]], e = b2.connectivity[b2.offsets[f] + 1];
      for (int l = 0; l < top; ++l) addFace(*to, {id(a, l), id(e, l), id(e, l + 1), id(a, l + 1)});
    }
  }
  for (mesh::BoundarySet* b : {&wall, &wake, &symmetry, &far}) m.boundaries.push_back(std::move(*b));
  return m;
}

// A rectangular wing of aspect ratio 4 (semispan 2 chords on a symmetry plane): the sheet's
// stations must carry less circulation than the 2D section, falling towards the tip (a zero
// station: the sheet's free edge), and CL must fall as lifting-line theory says, roughly.
TEST(PotentialKutta3D, RectangularWingLosesLiftTowardsTheTip) {
  KarmanTrefftzSpec spec;
  spec.h_wall = 0.08;
  spec.h_far = 4;
  spec.fill_inside = true;
  const mesh::RawMesh m2 = meshKarmanTrefftz(spec);
  const Section section = karmanTrefftzContour(spec);
  const double chord = std::hypot(section.points[0][0] - section.points[section.leading_edge][0],
                                  section.points[0][1] - section.points[section.leading_edge][1]);
  const double semispan = 2 * chord;
  std::vector<double> z;
  const int wing_layers = 8;
  for (int l = 0; l <= wing_layers; ++l) z.push_back(semispan * l / wing_layers);
  for (double dz = 0.4 * chord; z.back() < 3 * semispan; dz *= 1.4) z.push_back(z.back() + dz);
  const mesh::RawMesh m3 = extrudeWing(m2, section.points, z, wing_layers);
  const double alpha = 4 * kPi / 180;
  PotentialOptions o;
  o.freestream = {std::cos(alpha), std::sin(alpha), 0};
  o.reference_chord = chord;
  o.reference_span = semispan;
  KarmanTrefftzSpec section_only = spec;
  section_only.fill_inside = false;
  const PotentialResult r2 = solvePotential(meshKarmanTrefftz(section_only), o);
  const PotentialResult r3 = solvePotential(m3, o);
  // The section's lift slope: CL_2D = a0 (alpha + beta), beta the zero-lift angle of the circle map.
  const double ar = 2 * semispan / chord, beta = std::atan2(spec.centre_y, 1 + spec.centre_x);
  const double a0 = r2.lift_coefficient / (alpha + beta);
  const double lifting_line = 1 / (1 + a0 / (kPi * ar)),
               helmbold = 1 / (std::sqrt(1 + std::pow(a0 / (kPi * ar), 2)) + a0 / (kPi * ar));
  std::printf("rectangular wing AR %.1f: %zu cells, %lld unknowns, %.2f s; Gamma/Gamma_2D by station:", ar,
              m3.cellCount(), r3.unknowns, r3.wall_time_s);
  for (double g : r3.span_circulation) std::printf(" %.3f", g / r2.circulation);
  std::printf("; CL/CL_2D %.3f (lifting line %.3f, Helmbold %.3f)\n", r3.lift_coefficient / r2.lift_coefficient,
              lifting_line, helmbold);
  ASSERT_EQ(r3.span_circulation.size(), static_cast<std::size_t>(wing_layers));  // the tip is the zero station
  EXPECT_LT(r3.span_circulation.front(), r2.circulation);
  for (std::size_t k = 2; k < r3.span_circulation.size(); ++k)  // the root pair may be level
    EXPECT_LT(r3.span_circulation[k], r3.span_circulation[k - 1]) << k;
  EXPECT_LT(r3.span_circulation.back(), 0.7 * r3.span_circulation.front());
  // A coarse mesh (8 layers on the semispan): within 0.06 of the band the two theories span.
  const double ratio = r3.lift_coefficient / r2.lift_coefficient;
  EXPECT_GT(ratio, helmbold - 0.06);
  EXPECT_LT(ratio, lifting_line + 0.06);
}

// ---- 3D: the GLC-305 wing on its symmetry plane, non-lifting ------------------------------------

TEST(PotentialWing, NonLiftingFlowOnTheCoarseWing) {
  WingMeshSpec spec;
  spec.section = glc305();
  const mesh::RawMesh m = meshWing(spec);
  PotentialOptions o;
  const PotentialResult r = solvePotential(m, o);
  const std::vector<char> used = usedNodes(m);
  double vz_sym = 0, vmax = 0;
  std::size_t n_sym = 0;
  for (const mesh::BoundarySet& b : m.boundaries)
    if (b.name == kSymmetry)
      for (std::int64_t id : b.connectivity) vz_sym = std::max(vz_sym, std::fabs(r.velocity[3 * id + 2])), ++n_sym;
  for (std::size_t i = 0; i < m.nodeCountTotal(); ++i)
    if (used[i]) vmax = std::max(vmax, std::hypot(r.velocity[3 * i], r.velocity[3 * i + 1], r.velocity[3 * i + 2]));
  std::printf(
      "GLC-305 wing (coarse): %zu cells, %lld unknowns, nnz(L) %lld, %.2f s; max speed %.3f; max |v_z| on the "
      "symmetry plane %.2e\n",
      m.cellCount(), r.unknowns, r.nonzeros_factor, r.wall_time_s, vmax, vz_sym);
  EXPECT_FALSE(r.lifting);
  EXPECT_LT(r.residual, 1e-8);
  EXPECT_GT(vmax, 1.05);  // the wing speeds the flow up ...
  EXPECT_LT(vmax, 3.0);   // ... but a subsonic section at 0 deg does not triple it
  // The symmetry plane is impermeable: the recovered v_z there is one-sided, so only small.
  EXPECT_LT(vz_sym, 0.2);
}

/// The coarse GLC-305 wing with its wake sheet, and the options of a lifting solve at 4 deg (CL on
/// the mean geometric chord and the semispan).
struct LiftingWing {
  mesh::RawMesh mesh;
  PotentialOptions options;
};

LiftingWing coarseLiftingWing() {
  WingMeshSpec spec;
  spec.section = glc305();
  spec.wake = true;
  LiftingWing w{meshWing(spec), {}};
  const Planform& p = spec.planform;
  const double area = 0.5 * (p.root_chord + p.tip_chord) * p.semispan;
  const double alpha = 4 * kPi / 180;
  w.options.freestream = {std::cos(alpha), std::sin(alpha), 0};
  w.options.reference_chord = area / p.semispan;
  w.options.reference_span = p.semispan;
  return w;
}

// The lifting GLC-305 wing (meshWing with its wake sheet): the circulation falls towards the tip
// and CL is of the size a swept, washed-out wing of aspect ratio 6.8 has at 4 degrees.
// Helmbold-Diederich gives CL_alpha = 2 pi A / (2 + sqrt(A^2 (1 + tan^2 L_c/2) + 4)) = 4.45 / rad
// (A = 6.8, half-chord sweep 21.9 deg); with the chord-weighted mean washout (-1.7 deg) and the
// section's zero-lift angle from our own 2D solve (CL(0) = 0.062: about -0.5 deg) that is CL ~ 0.22.
// The coarse mesh gives 0.13 (24 stations; 0.12 with all 149) and -0.17 at 0 deg: a lift slope of
// 4.27 / rad, 4% under Helmbold, but a zero-lift level about 0.08 lower than the simple estimate
// (which weights the washout by chord, not by the span loading). The band is the estimate's
// -55%/+35%.
TEST(PotentialWing, LiftingFlowOnTheCoarseWing) {
  const LiftingWing w = coarseLiftingWing();
  const mesh::RawMesh& m = w.mesh;
  const PotentialOptions& o = w.options;
  const PotentialResult r = solvePotential(m, o);
  std::printf(
      "GLC-305 wing at 4 deg (coarse): %zu cells, %lld unknowns, %zu stations, %.2f s; CL %.4f; Gamma root %.4f "
      "mid %.4f tip-most %.4f\n",
      m.cellCount(), r.unknowns, r.span_circulation.size(), r.wall_time_s, r.lift_coefficient,
      r.span_circulation.empty() ? 0.0 : r.span_circulation.front(),
      r.span_circulation.empty() ? 0.0 : r.span_circulation[r.span_circulation.size() / 2],
      r.span_circulation.empty() ? 0.0 : r.span_circulation.back());
  ASSERT_TRUE(r.lifting);
  ASSERT_GE(r.span_circulation.size(), 4u);
  EXPECT_LT(r.span_circulation.back(), r.span_circulation[r.span_circulation.size() / 2]);
  EXPECT_GT(r.lift_coefficient, 0.10);
  EXPECT_LT(r.lift_coefficient, 0.30);
}

// Grouping the trailing edge into PotentialOptions::max_wake_stations stations (what makes the
// production wing affordable: one CG solve per station) moves the coarse wing's lift from the
// all-stations solve (149 stations) by about 10% at 12 stations, and the circulation at each
// station by under 7% of the root's: within the discretisation error of the coarse mesh.
TEST(PotentialWing, GroupedWakeStationsMatchEveryStation) {
  const LiftingWing w = coarseLiftingWing();
  const mesh::RawMesh& m = w.mesh;
  PotentialOptions o = w.options;
  o.max_wake_stations = 0;
  const PotentialResult all = solvePotential(m, o);
  o.max_wake_stations = 12;
  const PotentialResult grouped = solvePotential(m, o);
  std::printf("GLC-305 wing at 4 deg (coarse): %zu stations CL %.4f (%.2f s); %zu stations CL %.4f (%.2f s)\n",
              all.span_circulation.size(), all.lift_coefficient, all.wall_time_s, grouped.span_circulation.size(),
              grouped.lift_coefficient, grouped.wall_time_s);
  ASSERT_GT(all.span_circulation.size(), 100u);
  ASSERT_LE(grouped.span_circulation.size(), 12u);
  ASSERT_GE(grouped.span_circulation.size(), 8u);
  ASSERT_EQ(grouped.span_position.size(), grouped.span_circulation.size());
  for (std::size_t k = 1; k < grouped.span_position.size(); ++k)
    EXPECT_GT(grouped.span_position[k], grouped.span_position[k - 1]);
  EXPECT_NEAR(grouped.lift_coefficient, all.lift_coefficient, 0.15 * all.lift_coefficient);
  // Gamma of each grouped station against the all-stations Gamma at the same trailing-edge node.
  for (std::size_t k = 0; k + 1 < grouped.span_position.size(); ++k) {
    const auto it = std::find(all.span_position.begin(), all.span_position.end(), grouped.span_position[k]);
    ASSERT_NE(it, all.span_position.end());
    const double g = all.span_circulation[static_cast<std::size_t>(it - all.span_position.begin())];
    EXPECT_NEAR(grouped.span_circulation[k], g, 0.10 * all.span_circulation.front()) << k;
  }
}

// ---- lift: NACA 23012 at 4 degrees --------------------------------------------------------------

/// Thin-airfoil zero-lift angle of the NACA 230 mean line (Abbott & von Doenhoff 4.3: m = 0.2025,
/// k1 = 15.957): alpha_L0 = -(1/pi) int_0^pi dyc/dx (cos t - 1) dt, x = (1 - cos t) / 2.
double thinAirfoilZeroLiftAngle230() {
  const double m = 0.2025, k1 = 15.957;
  auto slope = [&](double x) {
    return x < m ? k1 / 6 * (3 * x * x - 6 * m * x + m * m * (3 - m)) : -k1 * m * m * m / 6;
  };
  const int n = 200000;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double t = kPi * (i + 0.5) / n;
    sum += slope(0.5 * (1 - std::cos(t))) * (std::cos(t) - 1);
  }
  return -sum * (kPi / n) / kPi;
}

TEST(PotentialKutta, Naca23012AtFourDegrees) {
  const double alpha_deg = 4, alpha = alpha_deg * kPi / 180;
  AirfoilMeshSpec spec;
  spec.section = naca23012();
  spec.aoa_deg = alpha_deg;
  const mesh::RawMesh m = meshAirfoil(spec);
  PotentialOptions o;
  o.reference_chord = spec.chord;
  const PotentialResult r = solvePotential(m, o);
  const double alpha_l0 = thinAirfoilZeroLiftAngle230();
  const double cl_thin = 2 * kPi * (alpha - alpha_l0);
  const double cl_panel = testing::hessSmith(spec.section.points, alpha, 1.0).lift_coefficient;
  const double cl_panel_fine = testing::hessSmith(naca23012(400).points, alpha, 1.0).lift_coefficient;
  std::printf("Hess-Smith CL with 240 / 800 panels: %.4f / %.4f\n", cl_panel, cl_panel_fine);
  std::printf(
      "NACA 23012 at %.0f deg: %zu nodes, %zu cells; CL %.4f (Gamma %.4f m^2/s at U = 1, %.3f s); "
      "Hess-Smith (%zu panels) %.4f (%+.2f%%); thin airfoil (alpha_L0 %.3f deg) %.4f (%+.2f%%)\n",
      alpha_deg, m.nodeCountTotal(), m.cellCount(), r.lift_coefficient, r.circulation, r.wall_time_s,
      spec.section.points.size(), cl_panel, 100 * (r.lift_coefficient / cl_panel - 1), alpha_l0 * 180 / kPi, cl_thin,
      100 * (r.lift_coefficient / cl_thin - 1));
  EXPECT_TRUE(r.lifting);
  EXPECT_NEAR(alpha_l0 * 180 / kPi, -1.2, 0.15);
  EXPECT_NEAR(r.lift_coefficient / cl_panel, 1.0, 0.03);
  // Thin-airfoil theory leaves out thickness, which raises the potential-flow lift slope by about
  // 0.77 t/c (Joukowski airfoils): ~9% for 12%; the panel method is the few-percent check.
  EXPECT_GT(r.lift_coefficient / cl_thin, 1.0);
  EXPECT_LT(r.lift_coefficient / cl_thin, 1.15);
}

// ---- compressibility ----------------------------------------------------------------------------

TEST(PotentialMach, ZeroIsIncompressibleAndPerturbationsScaleWithBeta) {
  KarmanTrefftzSpec spec;
  spec.h_wall = 0.04;
  spec.h_far = 2;
  const mesh::RawMesh m = meshKarmanTrefftz(spec);
  PotentialOptions o;
  o.freestream = {std::cos(0.05), std::sin(0.05), 0};
  const PotentialResult inc = solvePotential(m, o);
  o.mach = 0;
  const PotentialResult m0 = solvePotential(m, o);
  EXPECT_EQ(m0.velocity, inc.velocity);
  EXPECT_EQ(m0.circulation, inc.circulation);
  o.mach = 0.6;
  const PotentialResult m6 = solvePotential(m, o);
  const double beta = std::sqrt(1 - 0.36);
  EXPECT_NEAR(m6.circulation, inc.circulation / beta, 1e-12);
  EXPECT_NEAR(m6.lift_coefficient, inc.lift_coefficient / beta, 1e-12);
  double worst = 0;
  for (std::size_t i = 0; i < inc.velocity.size(); ++i) {
    const double U = o.freestream[i % 3];
    worst = std::max(worst, std::fabs((m6.velocity[i] - U) - (inc.velocity[i] - U) / beta));
  }
  EXPECT_LT(worst, 1e-12);
  o.mach = 1.0;
  EXPECT_THROW(solvePotential(m, o), InputError);
}

// ---- solvers and bad input ----------------------------------------------------------------------

TEST(PotentialSolver, ConjugateGradientMatchesCholesky) {
  const mesh::RawMesh m = meshSphere(1, 6, 0.3, 2);
  PotentialOptions o;
  o.linear_solver = LinearSolver::Cholesky;
  const PotentialResult direct = solvePotential(m, o);
  o.linear_solver = LinearSolver::ConjugateGradient;
  const PotentialResult cg = solvePotential(m, o);
  double worst = 0;
  for (std::size_t i = 0; i < cg.velocity.size(); ++i)
    worst = std::max(worst, std::fabs(cg.velocity[i] - direct.velocity[i]));
  std::printf("CG: %d iterations, residual %.2e; max |v_cg - v_cholesky| %.2e\n", cg.cg_iterations, cg.residual, worst);
  EXPECT_GT(cg.cg_iterations, 0);
  EXPECT_LT(worst, 1e-6);
}

void expectInputError(const mesh::RawMesh& m, const PotentialOptions& o, const std::string& needle) {
  try {
    solvePotential(m, o);
    ADD_FAILURE() << "no error; expected one containing \"" << needle << "\"";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_NE(what.find(m.source), std::string::npos) << what;
  }
}

TEST(PotentialErrors, BadInputIsRefusedWithTheMeshName) {
  mesh::RawMesh m = mesh::planarMesh(4, 4, {0, 0, 0}, {1, 1, 0}, 0, 1);
  m.source = "square.vtu";
  PotentialOptions o;
  o.farfield = {"inlet"};
  expectInputError(m, o, "no far-field boundary");
  o = PotentialOptions{};
  mesh::RawMesh bad = m;
  bad.points[4] = NAN;
  expectInputError(bad, o, "non-finite");
  bad = m;
  for (std::int64_t k = bad.offsets[0]; k < bad.offsets[1]; ++k) bad.points[3 * bad.connectivity[k]] = 0.5;
  expectInputError(bad, o, "degenerate");
  o.freestream = {0, 0, 0};
  expectInputError(m, o, "freestream");
  o = PotentialOptions{};
  // A "wake" that does not reach the far field from a wall node.
  bad = m;
  mesh::BoundarySet wake;
  wake.name = kWake;
  wake.types = {mesh::CellType::Line};
  wake.connectivity = {6, 7};
  wake.offsets = {0, 2};
  bad.boundaries.push_back(wake);
  expectInputError(bad, o, "wake cut");
  // An island of cells with no far-field node: the matrix is singular.
  bad = m;
  for (mesh::BoundarySet& b : bad.boundaries)
    if (b.name == kFarfield) b.connectivity.assign(b.connectivity.size(), b.connectivity[0]);
  bad.points.insert(bad.points.end(), {5, 5, 0, 6, 5, 0, 5, 6, 0});
  const auto n0 = static_cast<std::int64_t>(bad.nodeCountTotal()) - 3;
  bad.types.push_back(mesh::CellType::Triangle);
  bad.connectivity.insert(bad.connectivity.end(), {n0, n0 + 1, n0 + 2});
  bad.offsets.push_back(static_cast<std::int64_t>(bad.connectivity.size()));
  expectInputError(bad, o, "singular");
}

// ---- measurement (not run by default): time and memory of a ~1M-cell 3D solve -------------------
// build-solver/tests/flowgen_tests --gtest_also_run_disabled_tests --gtest_filter='PotentialScale*'
TEST(PotentialScale, DISABLED_MillionCellSphere) {
  const auto t0 = std::chrono::steady_clock::now();
  const mesh::RawMesh m = meshSphere(1, 8, 0.05, 0.4);
  const double t_mesh = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rusage before{};
  getrusage(RUSAGE_SELF, &before);
  PotentialOptions o;
  const char* solver = std::getenv("ICETRAJ_POTENTIAL_SOLVER");
  if (solver && std::string(solver) == "cg") o.linear_solver = LinearSolver::ConjugateGradient;
  if (solver && std::string(solver) == "cholesky") o.linear_solver = LinearSolver::Cholesky;
  const PotentialResult r = solvePotential(m, o);
  rusage after{};
  getrusage(RUSAGE_SELF, &after);
  std::printf(
      "1M sphere: %zu cells, %zu nodes, meshing %.1f s; solve %.1f s, %lld unknowns, nnz(L) %lld, %d CG iterations, "
      "residual %.2e, "
      "peak RSS %.2f GB (%.2f GB before the solve); max wall speed %.4f\n",
      m.cellCount(), m.nodeCountTotal(), t_mesh, r.wall_time_s, r.unknowns, r.nonzeros_factor, r.cg_iterations,
      r.residual, after.ru_maxrss / 1048576.0, before.ru_maxrss / 1048576.0, maxSpeedOn(m, r, kWall));
}

// The NACA 23012 at 4 degrees on the production mesh (the CL the coarse test checks, converged).
TEST(PotentialScale, DISABLED_Naca23012Production) {
  AirfoilMeshSpec spec;
  spec.section = naca23012();
  spec.aoa_deg = 4;
  spec.size = MeshSize::Production;
  const mesh::RawMesh m = meshAirfoil(spec);
  PotentialOptions o;
  o.reference_chord = spec.chord;
  const PotentialResult r = solvePotential(m, o);
  std::printf("NACA 23012 production: %zu cells, %lld unknowns, nnz(L) %lld, %.2f s; CL %.4f\n", m.cellCount(),
              r.unknowns, r.nonzeros_factor, r.wall_time_s, r.lift_coefficient);
}

}  // namespace
}  // namespace icetraj::flowgen

// release.region (io/case/release_region.hpp, io/campaign/release_region_sampling.hpp): the
// points are uniform by length or area (moments and shares against their exact values), the
// standoff lies along the normal, orientation: surface puts body z on it, and the case file
// refuses regions that describe nothing, with the key and the line.
#include "io/campaign/release_region_sampling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "io/campaign/sampling.hpp"
#include "io/case/case_file.hpp"
#include "kernel/error.hpp"
#include "kernel/rotation.hpp"
#include "kernel/vec3.hpp"
#include "mesh/block_mesh.hpp"
#include "mesh/mesh.hpp"

namespace icetraj::io {
namespace {

using kernel::cross;
using kernel::dot;
using kernel::norm;
using kernel::sub;

constexpr std::int64_t kN = 40000;

/// Sample k's deviates: independent Philox uniforms (seed 11), as sampling: random gives them.
double dev(std::int64_t k, int j) { return uniform01(11, std::uint64_t(k), std::uint64_t(j)); }

/// |x - expected| within 4.5 standard errors of a proportion p over kN draws.
void expectShare(double count, double p, const char* what) {
  const double se = std::sqrt(p * (1 - p) / double(kN));
  EXPECT_NEAR(count / double(kN), p, 4.5 * se) << what;
}

ReleaseRegion segment(const Vec3& a, const Vec3& b) {
  ReleaseRegion r;
  r.kind = RegionKind::Segment;
  r.points = {a, b};
  return r;
}

TEST(ReleaseRegion, SegmentPointsHaveTheUniformMeanAndVariance) {
  const Vec3 a{1, -2, 0.5}, b{3, 2, -0.5};
  const RegionSampler s(segment(a, b), false, "t.yaml:1");
  EXPECT_DOUBLE_EQ(s.measure(), norm(sub(b, a)));
  // The parameter along A -> B of a uniform point: mean 1/2, variance 1/12.
  double sum = 0, sum2 = 0;
  for (std::int64_t k = 0; k < kN; ++k) {
    const Vec3 p = s.at(dev(k, 0), dev(k, 1)).point;
    const double t = dot(sub(p, a), sub(b, a)) / dot(sub(b, a), sub(b, a));
    EXPECT_NEAR(norm(cross(sub(p, a), sub(b, a))), 0, 1e-12);  // on the line
    sum += t, sum2 += t * t;
  }
  const double mean = sum / kN, var = sum2 / kN - mean * mean;
  EXPECT_NEAR(mean, 0.5, 4.5 * std::sqrt(1.0 / 12 / kN));
  EXPECT_NEAR(var, 1.0 / 12, 4.5 * std::sqrt(1.0 / 180 / kN));  // var of U^2-type: (1/80 - 1/144)
  // Monotone in u0 (strata of u0 are strata of the segment): the ends at u0 = 0 and 1.
  EXPECT_NEAR(norm(sub(s.at(0, 0.5).point, a)), 0, 1e-12);
  EXPECT_NEAR(norm(sub(s.at(1, 0.5).point, b)), 0, 1e-12);
}

TEST(ReleaseRegion, PolylinePiecesGetTheirShareOfTheLength) {
  ReleaseRegion r;
  r.kind = RegionKind::Polyline;
  r.points = {{0, 0, 0}, {1, 0, 0}, {1, 3, 0}, {1, 3, 0}, {1, 3, 4}};  // lengths 1, 3, 0, 4
  const RegionSampler s(r, false, "t.yaml:1");
  EXPECT_DOUBLE_EQ(s.measure(), 8);
  EXPECT_EQ(s.pieceCount(), 3u);  // the repeated point draws nothing
  double first = 0, second = 0, third = 0;
  for (std::int64_t k = 0; k < kN; ++k) {
    const Vec3 p = s.at(dev(k, 0), 0).point;
    if (p[1] == 0) ++first;
    else if (p[2] == 0) ++second;
    else ++third;
  }
  expectShare(first, 1.0 / 8, "first piece");
  expectShare(second, 3.0 / 8, "second piece");
  expectShare(third, 4.0 / 8, "third piece");
}

TEST(ReleaseRegion, RectangleSubRectangleGetsItsAreaShare) {
  ReleaseRegion r;
  r.kind = RegionKind::Rectangle;
  r.center = {1, 2, 3};
  r.u = {2, 0, 0};
  r.v = {0, 1, 1};  // half-edges: a 4 x 2 sqrt(2) rectangle, tilted
  const RegionSampler s(r, false, "t.yaml:1");
  EXPECT_NEAR(s.measure(), 4 * 2 * std::sqrt(2.0), 1e-12);
  double inside = 0;
  for (std::int64_t k = 0; k < kN; ++k) {
    const RegionPoint q = s.at(dev(k, 0), dev(k, 1));
    const Vec3 d = sub(q.point, r.center);
    const double a = dot(d, r.u) / dot(r.u, r.u), b = dot(d, r.v) / dot(r.v, r.v);  // in [-1, 1]
    ASSERT_LE(std::abs(a), 1 + 1e-12);
    ASSERT_LE(std::abs(b), 1 + 1e-12);
    EXPECT_NEAR(dot(d, q.normal), 0, 1e-12);  // in the plane
    inside += a > -0.2 && a < 0.6 && b > 0.5;  // 0.8/2 of a times 0.5/2 of b
  }
  expectShare(inside, 0.4 * 0.25, "sub-rectangle");
}

TEST(ReleaseRegion, DiskRingAndSectorGetTheirAreaShares) {
  ReleaseRegion r;
  r.kind = RegionKind::Disk;
  r.center = {0, 1, 0};
  r.normal = kernel::unit(Vec3{1, 1, 0});
  r.radius = 2;
  const RegionSampler s(r, false, "t.yaml:1");
  EXPECT_NEAR(s.measure(), std::numbers::pi * 4, 1e-12);
  double ring = 0, sector = 0;
  for (std::int64_t k = 0; k < kN; ++k) {
    const RegionPoint q = s.at(dev(k, 0), dev(k, 1));
    const Vec3 d = sub(q.point, r.center);
    ASSERT_NEAR(dot(d, *r.normal), 0, 1e-12);
    const double rad = norm(d);
    ASSERT_LE(rad, 2 + 1e-12);
    ring += rad > 1 && rad < 1.5;                    // (1.5^2 - 1) / 4 of the area
    sector += dot(d, q.tangent) > 0 && dot(d, cross(*r.normal, q.tangent)) > 0;  // a quarter
  }
  expectShare(ring, (2.25 - 1) / 4, "ring 1 < r < 1.5");
  expectShare(sector, 0.25, "quadrant");
}

/// A block [0, 1]^3 of 4 x 3 x 2 hexahedra whose x coordinates are squared: the wall (z = 0)
/// faces have widths 1/16, 3/16, 5/16, 7/16 along x, so areas in the ratio 1 : 3 : 5 : 7.
mesh::UnstructuredMesh stretchedBlock() {
  mesh::BlockSpec b;
  b.nx = 4, b.ny = 3, b.nz = 2;
  b.mix = mesh::BlockMix::Hexahedra;
  mesh::RawMesh raw = mesh::blockMesh(b);
  for (std::size_t i = 0; i < raw.points.size(); i += 3) raw.points[i] *= raw.points[i];
  mesh::MeshOptions geometry_only;
  geometry_only.velocity.clear();
  return mesh::buildMesh(raw, geometry_only);
}

ReleaseRegion boundary(const std::string& name) {
  ReleaseRegion r;
  r.kind = RegionKind::Boundary;
  r.boundary = name;
  r.boundary_line = 7;
  return r;
}

TEST(ReleaseRegion, BoundaryFacesAreChosenByTheirArea) {
  const mesh::UnstructuredMesh m = stretchedBlock();
  const RegionSampler s(boundary("wall"), m, "t.yaml");
  EXPECT_NEAR(s.measure(), 1.0, 1e-12);
  EXPECT_EQ(s.pieceCount(), 24u);  // 12 quads, two triangles each
  double column[4] = {0, 0, 0, 0}, last_x = 0;
  for (std::int64_t k = 0; k < kN; ++k) {
    const RegionPoint q = s.at(dev(k, 0), dev(k, 1));
    ASSERT_EQ(q.point[2], 0);
    ASSERT_GE(q.face, 0);
    ASSERT_LT(q.face, 12);
    // Out of the body into the air: the cells are above the wall.
    EXPECT_NEAR(q.normal[2], 1, 1e-12);
    const int col = std::min(3, int(std::sqrt(q.point[0]) * 4));
    ++column[col];
    if (col == 3) last_x += q.point[0];
  }
  for (int c = 0; c < 4; ++c) expectShare(column[c], (2 * c + 1) / 16.0, ("column " + std::to_string(c)).c_str());
  // Within a face the points are uniform too (x^2 stretching leaves each face a rectangle): the
  // mean x over the last column is its middle, (9/16 + 1) / 2.
  EXPECT_NEAR(last_x / column[3], 25.0 / 32, 4.5 * (7.0 / 16) / std::sqrt(12 * column[3]));
}

TEST(ReleaseRegion, ABoxKeepsTheFacesWhoseCentroidIsInIt) {
  const mesh::UnstructuredMesh m = stretchedBlock();
  ReleaseRegion r = boundary("wall");
  r.box = std::array<Vec3, 2>{Vec3{0, 0, -1}, Vec3{0.3, 1, 1}};  // centroids x = 1/32, 5/32, 13/32, 25/32
  const RegionSampler s(r, m, "t.yaml");
  EXPECT_NEAR(s.measure(), 4.0 / 16, 1e-12);
  for (std::int64_t k = 0; k < 1000; ++k) EXPECT_LE(s.at(dev(k, 0), dev(k, 1)).point[0], 0.25 + 1e-12);
}

TEST(ReleaseRegion, AnUnknownBoundaryOrAnEmptyBoxIsRefusedWithTheKeyAndLine) {
  const mesh::UnstructuredMesh m = stretchedBlock();
  try {
    RegionSampler(boundary("wing"), m, "t.yaml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("release.region.boundary"), std::string::npos) << w;
    EXPECT_NE(w.find("\"wing\""), std::string::npos) << w;
    EXPECT_NE(w.find("it has: wall, farfield"), std::string::npos) << w;
    EXPECT_NE(w.find("t.yaml:7"), std::string::npos) << w;
  }
  ReleaseRegion r = boundary("wall");
  r.box = std::array<Vec3, 2>{Vec3{2, 2, 2}, Vec3{3, 3, 3}};
  r.box_line = 9;
  try {
    RegionSampler(r, m, "t.yaml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("release.region.box: no face"), std::string::npos) << w;
    EXPECT_NE(w.find("t.yaml:9"), std::string::npos) << w;
  }
}

TEST(ReleaseRegion, StandoffAndVelocityGoAlongTheLocalFrame) {
  const mesh::UnstructuredMesh m = stretchedBlock();
  ReleaseRegion r = boundary("wall");
  r.standoff = 0.01;
  r.velocity_surface = true;
  const RegionSampler s(r, m, "t.yaml");
  ReleaseSpec rel;
  rel.velocity = {1, 2, 3};  // [v_t, v_n, v_b]
  const RegionPoint q = s.at(0.3, 0.6);
  placeOnRegion(r, q, kernel::Model::Dof6, rel);
  EXPECT_NEAR(rel.position[2], 0.01, 1e-15);  // the wall's air side is +z
  EXPECT_DOUBLE_EQ(rel.position[0], q.point[0]);
  // t = x (the x axis projected on the wall), n = z, b = t x n = -y.
  EXPECT_NEAR(rel.velocity[0], 1, 1e-15);
  EXPECT_NEAR(rel.velocity[1], -3, 1e-15);
  EXPECT_NEAR(rel.velocity[2], 2, 1e-15);
}

TEST(ReleaseRegion, OrientationSurfacePutsBodyZOnTheNormal) {
  ReleaseRegion r;
  r.kind = RegionKind::Disk;
  r.center = {0, 0, 0};
  r.normal = kernel::unit(Vec3{1, 2, -2});
  r.radius = 1;
  r.orientation_surface = true;
  const RegionSampler s(r, false, "t.yaml:1");
  for (const double psi : {0.0, 0.7, -2.0}) {
    ReleaseSpec rel;
    rel.euler = Vec3{psi, 0, 0};
    const RegionPoint q = s.at(0.4, 0.8);
    placeOnRegion(r, q, kernel::Model::Dof6, rel);
    ASSERT_TRUE(rel.quaternion.has_value());
    const kernel::Mat3 R = kernel::bodyToInertial(*rel.quaternion);
    const Vec3 bz{R[0][2], R[1][2], R[2][2]}, bx{R[0][0], R[1][0], R[2][0]};
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(bz[i], (*r.normal)[i], 1e-12) << psi;
    // psi turns the plate about the normal: body x makes the angle psi with the tangent.
    EXPECT_NEAR(dot(bx, q.tangent), std::cos(psi), 1e-12);
    EXPECT_NEAR(dot(cross(q.tangent, bx), *r.normal), std::sin(psi), 1e-12);
  }
  // A pitch tilts body z off the normal by theta.
  ReleaseSpec rel;
  rel.euler = Vec3{0, 0.25, 0};
  placeOnRegion(r, s.at(0.4, 0.8), kernel::Model::Dof6, rel);
  const kernel::Mat3 R = kernel::bodyToInertial(*rel.quaternion);
  EXPECT_NEAR(R[0][2] * (*r.normal)[0] + R[1][2] * (*r.normal)[1] + R[2][2] * (*r.normal)[2], std::cos(0.25), 1e-12);
  // 3/4-DOF: the chord along the tangent, then the case's delta.
  ReleaseRegion seg = segment({0, 0, 0}, {1, 1, 0});
  seg.orientation_surface = true;
  const RegionSampler s2(seg, true, "t.yaml:1");
  ReleaseSpec planar;
  planar.orientation = 0.1;
  placeOnRegion(seg, s2.at(0.5, 0.5), kernel::Model::Dof3, planar);
  EXPECT_NEAR(planar.orientation, 0.1 + std::numbers::pi / 4, 1e-12);
}

// ---- the case file -------------------------------------------------------------------------

std::string caseWith(const std::string& release, const std::string& flowfield = "{type: uniform, velocity: [50, 0, 0]}") {
  return "name: region\nunits: si\nmodel: 6dof\nflowfield: " + flowfield +
         "\nfragment: {shape: square_plate, length: 0.1, thickness: 0.01}\naero: {model: flat_plate_6dof}\nrelease:\n" +
         release + "integration: {dt: 1e-3, t_max: 0.2}\n";
}

std::string errorOf(const std::string& text) {
  try {
    parseCase(text, "r.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ReleaseRegionCase, ReadsEachShapeInTheCaseUnits) {
  const Case c = parseCase(caseWith("  region: {segment: [[0, 0, 0], [1 ft, 0, 0]], normal: [0, 1, 0], standoff: 2 in}\n"),
                           "r.yaml");
  ASSERT_TRUE(c.release.region);
  EXPECT_EQ(c.release.region->kind, RegionKind::Segment);
  EXPECT_DOUBLE_EQ(c.release.region->points[1][0], 0.3048);
  EXPECT_DOUBLE_EQ(c.release.region->standoff, 2 * 0.0254);
  EXPECT_EQ(regionColumnNames(c.release.region), (std::vector<std::string>{"x0", "y0", "z0"}));
  const Case d = parseCase(caseWith("  region:\n    disk: {center: [0, 0, 0], normal: [0, 0, 2], radius: 1 cm}\n"
                                    "    orientation: surface\n    velocity_frame: surface\n"),
                           "r.yaml");
  EXPECT_EQ(d.release.region->kind, RegionKind::Disk);
  EXPECT_DOUBLE_EQ((*d.release.region->normal)[2], 1);
  EXPECT_TRUE(d.release.region->orientation_surface && d.release.region->velocity_surface);
}

TEST(ReleaseRegionCase, RegionsThatDescribeNothingAreRefusedWithTheKeyAndLine) {
  struct Bad {
    std::string release, expect;
  };
  for (const Bad& b : std::vector<Bad>{
           {"  region: {segment: [[1, 2, 3], [1, 2, 3]]}\n", "release.region.segment: the region has zero length"},
           {"  region: {polyline: [[1, 2, 3], [1, 2, 3], [1, 2, 3]]}\n", "release.region.polyline: the region has zero length"},
           {"  region: {rectangle: {center: [0, 0, 0], u: [1, 0, 0], v: [2, 0, 0]}}\n", "zero area"},
           {"  region: {disk: {center: [0, 0, 0], normal: [0, 0, 1], radius: 0}}\n", "release.region.disk.radius: the region has zero area"},
           {"  position: [0, 0, 0]\n  region: {segment: [[0, 0, 0], [1, 0, 0]]}\n", "not both (position is at line 8)"},
           {"  region: {boundary: wall}\n", "a boundary region needs flowfield.type: mesh"},
           {"  region: {segment: [[0, 0, 0], [1, 0, 0]], standoff: 1 cm}\n", "need the region's normal"},
           {"  region: {segment: [[0, 0, 0], [1, 0, 0]], box: {min: [0, 0, 0], max: [1, 1, 1]}}\n", "applies to a boundary region only"},
           {"  region: {segment: [[0, 0, 0], [1, 0, 0]], disk: {center: [0, 0, 0], normal: [0, 0, 1], radius: 1}}\n", "got two"},
           {"  region: {standoff: 1 cm}\n", "a region needs one shape"},
           {"  region: {segment: [[0, 0, 0], [1 s, 0, 0]]}\n", "release.region.segment[1][0]"},
       }) {
    const std::string w = errorOf(caseWith(b.release));
    EXPECT_NE(w.find(b.expect), std::string::npos) << b.release << " -> " << w;
    EXPECT_NE(w.find("r.yaml:"), std::string::npos) << w;
  }
  // A varied release.position would be overwritten by the region.
  const std::string w = errorOf(caseWith("  region: {segment: [[0, 0, 0], [1, 0, 0]]}\n") +
                                "monte_carlo:\n  samples: 10\n  vary:\n    release.position[0]: {uniform: [0, 1]}\n");
  EXPECT_NE(w.find("the case gives release.region"), std::string::npos) << w;
}

}  // namespace
}  // namespace icetraj::io

// The coarse gmsh meshes of flowgen/meshing.hpp: they must pass mesh::buildMesh(), contain the
// promised cell types and boundary sets, fill exactly the domain minus the body, and (2D) carry a
// wake cut that is a chain of interior mesh edges from the trailing-edge node to the far field.
// Each mesh is made once per suite (gmsh takes a second or two for the airfoils, a few for the wing).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <vector>

#include "flowgen/meshing.hpp"
#include "kernel/error.hpp"
#include "mesh/mesh.hpp"

namespace icetraj::flowgen {
namespace {
constexpr double kPi = std::numbers::pi;

const mesh::BoundarySet* findSet(const mesh::RawMesh& raw, const std::string& name) {
  for (const auto& b : raw.boundaries)
    if (b.name == name) return &b;
  return nullptr;
}

std::map<mesh::CellType, int> countTypes(const mesh::RawMesh& raw) {
  std::map<mesh::CellType, int> n;
  for (auto t : raw.types) ++n[t];
  return n;
}

mesh::MeshOptions geometryOnly() {
  mesh::MeshOptions o;
  o.velocity = {};
  o.walls = {};
  return o;
}

const double* node(const mesh::RawMesh& raw, std::int64_t v) { return &raw.points[3 * v]; }

// Signed area enclosed by a set of line faces (each edge a -> b contributes (a x b) / 2).
double enclosedArea(const mesh::RawMesh& raw, const mesh::BoundarySet& set) {
  double a = 0;
  for (std::size_t e = 0; e < set.types.size(); ++e) {
    const double* p = node(raw, set.connectivity[2 * e]);
    const double* q = node(raw, set.connectivity[2 * e + 1]);
    a += 0.5 * (p[0] * q[1] - q[0] * p[1]);
  }
  return a;
}

// How many cells of a 2D mesh have the edge (a, b).
std::map<std::pair<std::int64_t, std::int64_t>, int> edgeUse(const mesh::RawMesh& raw) {
  std::map<std::pair<std::int64_t, std::int64_t>, int> use;
  for (std::size_t c = 0; c < raw.types.size(); ++c) {
    const std::int64_t* n = raw.connectivity.data() + raw.offsets[c];
    const int nn = static_cast<int>(raw.offsets[c + 1] - raw.offsets[c]);
    for (int k = 0; k < nn; ++k) {
      const auto a = n[k], b = n[(k + 1) % nn];
      ++use[{std::min(a, b), std::max(a, b)}];
    }
  }
  return use;
}

// ---- 2D airfoils --------------------------------------------------------------------------------

struct AirfoilCase {
  AirfoilMeshSpec spec;
  mesh::RawMesh raw;
  mesh::UnstructuredMesh mesh;
};

class MeshingAirfoil : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    clean_ = make(naca23012(120), 4);
    iced_ = make(addGlazeIce(naca23012(120), GlazeIce{}), 0);
  }
  static void TearDownTestSuite() {
    clean_.reset();
    iced_.reset();
  }
  static std::unique_ptr<AirfoilCase> make(const Section& s, double aoa) {
    auto c = std::make_unique<AirfoilCase>();
    c->spec.section = s;
    c->spec.aoa_deg = aoa;
    c->raw = meshAirfoil(c->spec);
    c->mesh = mesh::buildMesh(c->raw, geometryOnly());
    return c;
  }
  static std::unique_ptr<AirfoilCase> clean_, iced_;
};
std::unique_ptr<AirfoilCase> MeshingAirfoil::clean_, MeshingAirfoil::iced_;

TEST_F(MeshingAirfoil, CoarseMeshesAreTrianglesWithAQuadLayerAndPassBuildMesh) {
  for (const AirfoilCase* c : {clean_.get(), iced_.get()}) {
    const auto n = countTypes(c->raw);
    EXPECT_EQ(c->raw.dimension, 2);
    EXPECT_GT(n.count(mesh::CellType::Triangle) ? n.at(mesh::CellType::Triangle) : 0, 1000);
    EXPECT_GT(n.count(mesh::CellType::Quad) ? n.at(mesh::CellType::Quad) : 0, 500);
    EXPECT_EQ(n.size(), 2u);
    EXPECT_GE(c->raw.cellCount(), 5000u);
    EXPECT_LE(c->raw.cellCount(), 30000u);
    for (std::int32_t k = 0; k < c->mesh.cellCount(); ++k) ASSERT_GT(c->mesh.cellVolume(k), 0.0) << k;
    for (const char* name : {kWall, kFarfield, kWake}) EXPECT_NE(findSet(c->raw, name), nullptr) << name;
    EXPECT_GE(c->mesh.findBoundary(kWall), 0);
    EXPECT_GE(c->mesh.findBoundary(kFarfield), 0);
    // Every hull face is wall or far field; the wake's faces are all interior.
    for (int b = 0; b < c->mesh.boundaryCount(); ++b) {
      const std::string& name = c->mesh.boundaryName(b);
      if (name == kWake)
        EXPECT_EQ(c->mesh.boundaryFaceCount(b), 0);
      else
        EXPECT_TRUE(name == kWall || name == kFarfield) << name;
    }
    for (const auto& w : c->mesh.warnings()) EXPECT_NE(w.find("wake"), std::string::npos) << w;
  }
}

TEST_F(MeshingAirfoil, AreaIsTheFarFieldDiskMinusTheAirfoil) {
  for (const AirfoilCase* c : {clean_.get(), iced_.get()}) {
    double area = 0;
    for (std::int32_t k = 0; k < c->mesh.cellCount(); ++k) area += c->mesh.cellVolume(k);
    const double chord = c->spec.chord, radius = c->spec.farfield_radius * chord;
    const double aoa = c->spec.aoa_deg * kPi / 180;
    const double cx = 0.5 * chord * std::cos(aoa), cy = -0.5 * chord * std::sin(aoa);
    // The far-field polygon: its nodes lie on the circle, each edge cuts a segment off the disk.
    const auto& far = *findSet(c->raw, kFarfield);
    double polygon = 0;
    for (std::size_t e = 0; e < far.types.size(); ++e) {
      const double* p = node(c->raw, far.connectivity[2 * e]);
      const double* q = node(c->raw, far.connectivity[2 * e + 1]);
      EXPECT_NEAR(std::hypot(p[0] - cx, p[1] - cy), radius, 1e-9 * radius);
      const double theta = 2 * std::asin(0.5 * std::hypot(q[0] - p[0], q[1] - p[1]) / radius);
      polygon += 0.5 * radius * radius * std::sin(theta);
    }
    EXPECT_NEAR(polygon, kPi * radius * radius, 0.01 * kPi * radius * radius);  // a fine enough circle
    const double airfoil = chord * chord * signedArea(c->spec.section);
    EXPECT_NEAR(area, polygon - airfoil, 1e-3 * airfoil);
    // The wall polygon is the airfoil to a small fraction of its area (splines through the points).
    EXPECT_NEAR(std::abs(enclosedArea(c->raw, *findSet(c->raw, kWall))), airfoil, 5e-3 * airfoil);
  }
  // The ice adds area.
  EXPECT_GT(std::abs(enclosedArea(iced_->raw, *findSet(iced_->raw, kWall))),
            std::abs(enclosedArea(clean_->raw, *findSet(clean_->raw, kWall))) * 1.01);
}

TEST_F(MeshingAirfoil, WakeIsAChainOfInteriorEdgesFromTheTrailingEdgeNodeToTheFarField) {
  for (const AirfoilCase* c : {clean_.get(), iced_.get()}) {
    const auto& raw = c->raw;
    const auto& wake = *findSet(raw, kWake);
    ASSERT_GT(wake.types.size(), 10u);
    for (auto t : wake.types) EXPECT_EQ(t, mesh::CellType::Line);
    // Ordered chain: edge k ends where edge k + 1 starts.
    for (std::size_t e = 0; e + 1 < wake.types.size(); ++e)
      EXPECT_EQ(wake.connectivity[2 * e + 1], wake.connectivity[2 * e + 2]) << e;
    // First node: exactly the trailing edge (section point 0, scaled and rotated), a wall node.
    const std::int64_t te = wake.connectivity.front();
    const double aoa = c->spec.aoa_deg * kPi / 180, chord = c->spec.chord;
    const double* p = node(raw, te);
    const Point2 s = c->spec.section.points[0];
    EXPECT_NEAR(p[0], chord * (s[0] * std::cos(aoa) + s[1] * std::sin(aoa)), 1e-12);
    EXPECT_NEAR(p[1], chord * (-s[0] * std::sin(aoa) + s[1] * std::cos(aoa)), 1e-12);
    const auto& wall = *findSet(raw, kWall);
    EXPECT_NE(std::find(wall.connectivity.begin(), wall.connectivity.end(), te), wall.connectivity.end());
    // Last node: on the far field.
    const std::int64_t end = wake.connectivity.back();
    const auto& far = *findSet(raw, kFarfield);
    EXPECT_NE(std::find(far.connectivity.begin(), far.connectivity.end(), end), far.connectivity.end());
    // No other wake node is on the wall or the far field, and every wake edge has a cell on each side.
    const std::set<std::int64_t> wall_nodes(wall.connectivity.begin(), wall.connectivity.end());
    const std::set<std::int64_t> far_nodes(far.connectivity.begin(), far.connectivity.end());
    const auto use = edgeUse(raw);
    for (std::size_t e = 0; e < wake.types.size(); ++e) {
      const auto a = wake.connectivity[2 * e], b = wake.connectivity[2 * e + 1];
      EXPECT_EQ(use.at({std::min(a, b), std::max(a, b)}), 2) << e;
      if (e > 0) {
        EXPECT_EQ(wall_nodes.count(a), 0u) << e;
      }
      if (e + 1 < wake.types.size()) {
        EXPECT_EQ(far_nodes.count(b), 0u) << e;
      }
    }
    // Two straight pieces: the quad layer's column from the trailing edge along the bisector of
    // the trailing-edge angle, then a line along +x to the far field.
    const std::size_t nn = wake.types.size() + 1;  // chain nodes
    auto chainNode = [&](std::size_t k) { return node(raw, k < nn - 1 ? wake.connectivity[2 * k] : end); };
    auto offLine = [](const double* a, const double* b, const double* q) {  // distance of q from line ab
      const double ux = b[0] - a[0], uy = b[1] - a[1];
      return std::abs(ux * (q[1] - a[1]) - uy * (q[0] - a[0])) / std::hypot(ux, uy);
    };
    const double* last = chainNode(nn - 1);
    std::size_t k = nn - 2;  // the column's top: the first node of the straight run that ends at `last`
    while (k > 0 && offLine(chainNode(k - 1), last, chainNode(nn - 2)) < 1e-9 * chord &&
           offLine(chainNode(k - 1), last, chainNode(k)) < 1e-9 * chord)
      --k;
    const double* top = chainNode(k);
    EXPECT_GE(k, 2u);  // the column has one edge per layer
    EXPECT_LT(std::hypot(top[0] - p[0], top[1] - p[1]), 0.02 * chord);
    for (std::size_t e = 1; e < k; ++e) EXPECT_LT(offLine(p, top, chainNode(e)), 1e-9 * chord) << e;
    for (std::size_t e = k; e + 1 < nn; ++e) {
      EXPECT_LT(offLine(top, last, chainNode(e)), 1e-9 * chord) << e;
      EXPECT_GT(chainNode(e + 1)[0], chainNode(e)[0]) << e;
    }
    EXPECT_LT(std::abs(last[1] - top[1]) / (last[0] - top[0]), 1e-5);  // along +x
    // The column leaves the trailing edge downstream, between the upper and lower surfaces.
    EXPECT_GT(top[0] - p[0], 0.5 * std::hypot(top[0] - p[0], top[1] - p[1]));
  }
}

TEST(MeshingAirfoilInput, BadSpecsAreRefusedWithInputError) {
  AirfoilMeshSpec spec;
  spec.section = naca23012(40);
  spec.chord = -1;
  EXPECT_THROW(meshAirfoil(spec), InputError);
  spec.chord = 1;
  spec.farfield_radius = 1;
  EXPECT_THROW(meshAirfoil(spec), InputError);
  spec.farfield_radius = 20;
  std::reverse(spec.section.points.begin() + 1, spec.section.points.end());  // clockwise
  EXPECT_THROW(meshAirfoil(spec), InputError);
}

// ---- 3D wing ------------------------------------------------------------------------------------

class MeshingWing : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    spec_ = new WingMeshSpec;
    spec_->section = glc305();
    raw_ = new mesh::RawMesh(meshWing(*spec_));
    mesh_ = new mesh::UnstructuredMesh(mesh::buildMesh(*raw_, geometryOnly()));
  }
  static void TearDownTestSuite() {
    delete mesh_;
    delete raw_;
    delete spec_;
  }
  static WingMeshSpec* spec_;
  static mesh::RawMesh* raw_;
  static mesh::UnstructuredMesh* mesh_;
};
WingMeshSpec* MeshingWing::spec_ = nullptr;
mesh::RawMesh* MeshingWing::raw_ = nullptr;
mesh::UnstructuredMesh* MeshingWing::mesh_ = nullptr;

TEST_F(MeshingWing, CoarseMeshIsTetrahedraWithPrismLayersAndPassesBuildMesh) {
  const auto n = countTypes(*raw_);
  EXPECT_EQ(raw_->dimension, 3);
  EXPECT_GT(n.count(mesh::CellType::Tetra) ? n.at(mesh::CellType::Tetra) : 0, 10000);
  EXPECT_GT(n.count(mesh::CellType::Wedge) ? n.at(mesh::CellType::Wedge) : 0, 5000);
  EXPECT_LT(raw_->cellCount(), 100000u);
  for (std::int32_t k = 0; k < mesh_->cellCount(); ++k) ASSERT_GT(mesh_->cellVolume(k), 0.0) << k;
  // Every hull face belongs to a named set: no "boundary" left over.
  ASSERT_EQ(mesh_->boundaryCount(), 3);
  for (const char* name : {kWing, kSymmetry, kFarfield}) {
    const int b = mesh_->findBoundary(name);
    ASSERT_GE(b, 0) << name;
    EXPECT_GT(mesh_->boundaryFaceCount(b), 100) << name;
  }
}

TEST_F(MeshingWing, SymmetryFacesLieInTheRootPlaneAndTheWingWithinThePlanform) {
  const auto& sym = *findSet(*raw_, kSymmetry);
  for (std::int64_t v : sym.connectivity) ASSERT_NEAR(node(*raw_, v)[2], 0.0, 1e-9) << v;
  const Planform& pf = spec_->planform;
  const auto& wing = *findSet(*raw_, kWing);
  double zmax = 0;
  for (std::int64_t v : wing.connectivity) {
    const double* p = node(*raw_, v);
    zmax = std::max(zmax, p[2]);
    EXPECT_GE(p[2], -1e-12);
    EXPECT_GE(p[0], -1e-9);
    EXPECT_LE(p[0], pf.leadingEdge(pf.semispan)[0] + pf.tip_chord + 1e-9);
    EXPECT_LE(std::abs(p[1]), 0.1 * pf.root_chord);
  }
  // The wing reaches its semispan (plus the root strip of a few millimetres).
  EXPECT_GT(zmax, pf.semispan);
  EXPECT_LT(zmax, pf.semispan + 0.02 * pf.root_chord);
}

TEST_F(MeshingWing, VolumeIsTheBoxMinusTheWing) {
  double volume = 0;
  for (std::int32_t k = 0; k < mesh_->cellCount(); ++k) volume += mesh_->cellVolume(k);
  const Planform& pf = spec_->planform;
  const double c = pf.root_chord, b = pf.semispan;
  const double box = (5 + 12) * c * 12 * c * 3 * b;  // x -5c .. 12c, y +-6c, z 0 .. 3b
  // Wing: section area (unit chord) times the integral of chord^2 over the span (twist keeps areas).
  const double section = signedArea(spec_->section);
  double wing = section * (c * c + c * pf.tip_chord + pf.tip_chord * pf.tip_chord) / 3 * b;
  // ... plus the root strip (the root section, as wide as the wing reaches past its semispan).
  double zmax = 0;
  for (std::int64_t v : findSet(*raw_, kWing)->connectivity) zmax = std::max(zmax, node(*raw_, v)[2]);
  wing += section * c * c * (zmax - b);
  EXPECT_NEAR(box - volume, wing, 0.01 * wing);
}

// Faces of the 3D cells as sorted node lists (tets: 4 triangles; wedges: 2 triangles, 3 quads).
std::map<std::vector<std::int64_t>, int> faceUse(const mesh::RawMesh& raw) {
  static const std::vector<std::vector<int>> tet{{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  static const std::vector<std::vector<int>> wedge{{0, 1, 2}, {3, 4, 5}, {0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}};
  std::map<std::vector<std::int64_t>, int> use;
  for (std::size_t c = 0; c < raw.types.size(); ++c) {
    const std::int64_t* n = raw.connectivity.data() + raw.offsets[c];
    const auto& faces = raw.types[c] == mesh::CellType::Tetra ? tet : wedge;
    if (raw.types[c] != mesh::CellType::Tetra && raw.types[c] != mesh::CellType::Wedge) continue;
    for (const auto& f : faces) {
      std::vector<std::int64_t> key;
      for (int k : f) key.push_back(n[k]);
      std::sort(key.begin(), key.end());
      ++use[key];
    }
  }
  return use;
}

TEST(MeshingWingWake, WakeSheetIsInteriorFromTheTrailingEdgeToTheOutflowFace) {
  WingMeshSpec spec;
  spec.section = glc305();
  spec.wake = true;
  const mesh::RawMesh raw = meshWing(spec);
  const mesh::UnstructuredMesh m = mesh::buildMesh(raw, geometryOnly());
  EXPECT_LT(raw.cellCount(), 120000u);
  const auto* wake = findSet(raw, kWake);
  ASSERT_NE(wake, nullptr);
  ASSERT_GT(wake->types.size(), 1000u);
  const int b = m.findBoundary(kWake);
  ASSERT_GE(b, 0);
  EXPECT_EQ(m.boundaryFaceCount(b), 0);  // no wake face on the hull
  // Every wake face (the layers' quads at the trailing edge, then the sheet's triangles) is a face
  // of exactly two cells.
  const auto use = faceUse(raw);
  std::set<std::int64_t> wake_nodes;
  for (std::size_t f = 0; f < wake->types.size(); ++f) {
    std::vector<std::int64_t> key(wake->connectivity.begin() + wake->offsets[f], wake->connectivity.begin() + wake->offsets[f + 1]);
    wake_nodes.insert(key.begin(), key.end());
    std::sort(key.begin(), key.end());
    const auto it = use.find(key);
    ASSERT_NE(it, use.end()) << "wake face " << f << " is no cell face";
    EXPECT_EQ(it->second, 2) << f;
  }
  // It starts on the wing (its trailing-edge corner line), reaches the outflow face x = 12 c and
  // the symmetry plane, and spans the wing.
  const std::set<std::int64_t> wing(findSet(raw, kWing)->connectivity.begin(), findSet(raw, kWing)->connectivity.end());
  int on_wing = 0;
  double xmax = -1e300, zmin = 1e300, zmax = -1e300;
  for (std::int64_t v : wake_nodes) {
    on_wing += wing.count(v) ? 1 : 0;
    xmax = std::max(xmax, node(raw, v)[0]);
    zmin = std::min(zmin, node(raw, v)[2]);
    zmax = std::max(zmax, node(raw, v)[2]);
  }
  const double c = spec.planform.root_chord;
  EXPECT_GT(on_wing, 50);
  EXPECT_NEAR(xmax, 12 * c, 1e-9 * c);
  EXPECT_NEAR(zmin, 0.0, 1e-9);
  EXPECT_GT(zmax, spec.planform.semispan);
}

TEST(MeshingWingInput, BadSpecsAreRefusedWithInputError) {
  WingMeshSpec spec;
  spec.section = naca23012(40);
  spec.planform.semispan = 0;
  EXPECT_THROW(meshWing(spec), InputError);
  spec.planform.semispan = 1;
  spec.planform.le_sweep_deg = 75;
  EXPECT_THROW(meshWing(spec), InputError);
}

}  // namespace
}  // namespace icetraj::flowgen

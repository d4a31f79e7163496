// The embedding layer's flowfields (api/engine.hpp: Field, FieldBuilder): uniform, read from a
// file, or built from the host's arrays, each array checked as it comes.
#include <cmath>
#include <limits>
#include <sstream>

#include "api/detail/arrays.hpp"
#include "api/detail/threads.hpp"
#include "api/engine.hpp"
#include "io/readers/mesh_readers.hpp"
#include "mesh/mesh.hpp"
#include "mesh/mesh_flow.hpp"

namespace icetraj::api {

using detail::checkLength;
using detail::checkValues;

// ---- Field ------------------------------------------------------------------------------------------

Field::Field(Field&&) noexcept = default;
Field& Field::operator=(Field&&) noexcept = default;
Field::~Field() = default;

Field Field::uniform(const Vec3& u) {
  detail::checkVec3("u", u.data());
  Field f;
  f.flow_ = std::make_unique<kernel::UniformFlow>(u);
  return f;
}

void Field::setMesh(std::unique_ptr<mesh::MeshFlowField> m) {
  mesh_ = m.get();
  boundaries_.clear();
  for (int b = 0; b < m->mesh().boundaryCount(); ++b) boundaries_.push_back(m->mesh().boundaryName(b));
  flow_ = std::move(m);
}

Field Field::read(const std::string& path, const ReadOptions& options) {
  if (path.empty()) throw InputError("path is empty");
  detail::checkNumber("length_scale", options.length_scale, detail::positive, "must be > 0");
  detail::checkNumber("velocity_scale", options.velocity_scale, detail::positive, "must be > 0");
  mesh::MeshOptions mo;
  mo.velocity.clear();
  std::istringstream names(options.velocity.empty() ? std::string("U") : options.velocity);
  for (std::string name; std::getline(names, name, ',');) {
    const auto first = name.find_first_not_of(' '), last = name.find_last_not_of(' ');  // ("Ux, Uy, Uz")
    mo.velocity.push_back(first == std::string::npos ? std::string() : name.substr(first, last - first + 1));
  }
  if (mo.velocity.size() != 1 && mo.velocity.size() != 3)
    throw InputError("velocity = \"" + options.velocity + "\": one field name, or three (\"Ux,Uy,Uz\")");
  mo.length_scale = options.length_scale;
  mo.velocity_scale = options.velocity_scale;
  Field f;
  f.setMesh(std::make_unique<mesh::MeshFlowField>(mesh::buildMesh(io::readMeshFile(path), mo)));
  return f;
}

void Field::setVelocity(std::span<const double> u) {
  if (!mesh_) {
    checkLength("u", u.size(), 3, 1, "uniform field (its velocity)");
    checkValues("u", u, 0, "", detail::finite, "not finite");
    // a new field object: a new id, so that nothing cached of the old velocity is read
    flow_ = std::make_unique<kernel::UniformFlow>(Vec3{u[0], u[1], u[2]});
    return;
  }
  mesh_->setNodeVelocity(u.data(), u.size());
}

void Field::setDensity(std::span<const double> rho) {
  if (!mesh_) throw StateError("rho: a uniform field takes no density (the batch's air_density applies)");
  mesh_->setNodeDensity(rho.data(), rho.size());
}

void Field::sample(std::span<const double> xyz, std::span<double> uvw, std::span<std::int64_t> cell) const {
  detail::checkWhole("xyz", xyz.size(), 3, "x, y, z triples");
  const std::size_t n = xyz.size() / 3;
  checkLength("uvw", uvw.size(), 3, n, "points");
  if (!cell.empty()) checkLength("cell", cell.size(), 1, n, "points");
  checkValues("xyz", xyz, 3, "point", detail::finite, "not finite");
  if (!mesh_) {
    const Vec3 w = flow_->uniformVelocity();
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) uvw[3 * i + std::size_t(a)] = w[std::size_t(a)];
    for (std::int64_t& c : cell) c = -1;
    return;
  }
  // (SoA for the engine's query: x, y, z, u, v, w; then flags, cells and where a cell holds the point)
  std::vector<double> soa(6 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t a = 0; a < 3; ++a) soa[a * n + i] = xyz[3 * i + a];
  std::vector<std::uint8_t> flag(n), inside(n);
  std::vector<std::int32_t> cells(n, -1);
  kernel::FlowQuery q;
  q.n = n;
  q.x = soa.data(), q.y = soa.data() + n, q.z = soa.data() + 2 * n;
  q.u = soa.data() + 3 * n, q.v = soa.data() + 4 * n, q.w = soa.data() + 5 * n;
  q.flag = flag.data(), q.cell = cells.data();
  {
    const detail::ScopedThreads scope(0);
    mesh_->sampleScattered(q, inside.data());
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const mesh::UnstructuredMesh& m = mesh_->mesh();
  for (std::size_t i = 0; i < n; ++i) {
    const bool ok = flag[i] == kernel::kFlowOk;  // inside, or outside in the freestream
    for (std::size_t a = 0; a < 3; ++a) uvw[3 * i + a] = ok ? soa[(3 + a) * n + i] : nan;
    if (!cell.empty()) cell[i] = ok && inside[i] ? m.fileCellId(cells[i]) : -1;
  }
}

std::int64_t Field::nodeCount() const { return mesh_ ? mesh_->mesh().nodeCount() : 0; }
std::int64_t Field::cellCount() const { return mesh_ ? mesh_->mesh().cellCount() : 0; }
int Field::dimension() const { return mesh_ ? mesh_->mesh().dimension() : 3; }

// ---- FieldBuilder ---------------------------------------------------------------------------------

struct FieldBuilder::Parts {
  int dimension = 3;
  mesh::RawMesh raw;
  bool nodes = false, cells = false;
  std::vector<double> velocity, density;
  std::vector<std::string> walls;
  mesh::MeshFlowOptions flow;
};

FieldBuilder::FieldBuilder(int dimension) : parts_(std::make_unique<Parts>()) {
  if (dimension != 2 && dimension != 3)
    throw InputError("dimension = " + std::to_string(dimension) + ": must be 2 or 3");
  parts_->dimension = dimension;
  parts_->raw.dimension = dimension;
  parts_->raw.source = "mesh";  // (buildMesh's messages: "mesh: cell 17 (hexahedron) is inverted ...")
}
FieldBuilder::~FieldBuilder() = default;
FieldBuilder::FieldBuilder(FieldBuilder&&) noexcept = default;
FieldBuilder& FieldBuilder::operator=(FieldBuilder&&) noexcept = default;

namespace {

/// The cell types a mesh of the dimension takes (faces: those of its boundary faces).
bool typeFits(mesh::CellType t, int dimension, bool faces) {
  using mesh::CellType;
  if (faces) return dimension == 2 ? t == CellType::Line : (t == CellType::Triangle || t == CellType::Quad);
  if (dimension == 2) return t == CellType::Triangle || t == CellType::Quad;
  return t == CellType::Tetra || t == CellType::Hexahedron || t == CellType::Wedge || t == CellType::Pyramid;
}

const char* typeList(int dimension, bool faces) {
  if (faces) return dimension == 2 ? "3 line" : "5 triangle, 9 quad";
  return dimension == 2 ? "5 triangle, 9 quad" : "10 tetra, 12 hexahedron, 13 wedge, 14 pyramid";
}

/// Cells (or boundary faces) from the host's arrays, checked: known types of the dimension,
/// offsets from 0 rising by each type's node count, node indices in range. `item`: "cell" or "face".
void checkedCells(std::span<const std::int32_t> types, std::span<const std::int64_t> offsets,
                  std::span<const std::int64_t> connectivity, int dimension, std::size_t nodes, const char* item,
                  std::vector<mesh::CellType>& out_types, std::vector<std::int64_t>& out_offsets,
                  std::vector<std::int64_t>& out_conn) {
  const bool faces = std::string_view(item) == "face";
  const std::size_t n = types.size();
  checkLength("offsets", offsets.size(), 1, n + 1, faces ? "faces + 1" : "cells + 1");
  out_types.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool byte = types[i] >= 0 && types[i] <= 255;
    const auto t = static_cast<mesh::CellType>(byte ? types[i] : 0);
    if (!byte || mesh::nodeCount(t) == 0 || !typeFits(t, dimension, faces))
      throw InputError("types[" + std::to_string(i) + "] = " + std::to_string(types[i]) + ": not a VTK type of a " +
                       std::to_string(dimension) + "D mesh's " + item + "s (" + typeList(dimension, faces) + ")");
    out_types[i] = t;
  }
  if (offsets[0] != 0) throw InputError("offsets[0] = " + std::to_string(offsets[0]) + ": must be 0");
  for (std::size_t i = 0; i < n; ++i) {
    const int k = mesh::nodeCount(out_types[i]);
    if (offsets[i + 1] - offsets[i] != k)
      throw InputError("offsets[" + std::to_string(i + 1) + "] = " + std::to_string(offsets[i + 1]) + " (" + item + " " +
                       std::to_string(i) + "): a " + mesh::toString(out_types[i]) + " takes " + std::to_string(k) +
                       " nodes, from offsets[" + std::to_string(i) + "] = " + std::to_string(offsets[i]));
  }
  checkLength("connectivity", connectivity.size(), 1, std::size_t(offsets[n]), "node slots (offsets[n])");
  std::size_t c = 0;
  for (std::size_t j = 0; j < connectivity.size(); ++j) {
    while (std::size_t(offsets[c + 1]) <= j) ++c;
    if (connectivity[j] < 0 || std::uint64_t(connectivity[j]) >= nodes)
      throw InputError("connectivity[" + std::to_string(j) + "] = " + std::to_string(connectivity[j]) + " (" + item +
                       " " + std::to_string(c) + "): node out of range (0.." + std::to_string(std::int64_t(nodes) - 1) +
                       ")");
  }
  out_offsets.assign(offsets.begin(), offsets.end());
  out_conn.assign(connectivity.begin(), connectivity.end());
}

}  // namespace

void FieldBuilder::nodes(std::span<const double> xyz) {
  if (parts_->nodes) throw StateError("xyz: the nodes are given already");
  detail::checkWhole("xyz", xyz.size(), 3, "x, y, z triples");
  if (xyz.empty()) throw InputError("xyz: no nodes");
  if (xyz.size() / 3 >= std::size_t(std::numeric_limits<std::int32_t>::max()))
    throw InputError("xyz: more than 2^31 - 1 nodes");
  checkValues("xyz", xyz, 3, "node", detail::finite, "not finite");
  parts_->raw.points.assign(xyz.begin(), xyz.end());
  parts_->nodes = true;
}

void FieldBuilder::cells(std::span<const std::int32_t> types, std::span<const std::int64_t> offsets,
                         std::span<const std::int64_t> connectivity) {
  if (!parts_->nodes) throw StateError("the nodes come first (nodes)");
  if (parts_->cells) throw StateError("the cells are given already");
  if (types.empty()) throw InputError("types: no cells");
  mesh::RawMesh& raw = parts_->raw;
  checkedCells(types, offsets, connectivity, parts_->dimension, raw.points.size() / 3, "cell", raw.types, raw.offsets,
               raw.connectivity);
  parts_->cells = true;
}

void FieldBuilder::boundary(const std::string& name, bool is_wall, std::span<const std::int32_t> types,
                            std::span<const std::int64_t> offsets, std::span<const std::int64_t> connectivity) {
  if (!parts_->nodes) throw StateError("the nodes come first (nodes)");
  if (name.empty()) throw InputError("name is empty");
  mesh::RawMesh& raw = parts_->raw;
  for (const mesh::BoundarySet& b : raw.boundaries)
    if (b.name == name) throw InputError("name = \"" + name + "\": a boundary of that name is given already");
  mesh::BoundarySet set;
  set.name = name;
  try {
    checkedCells(types, offsets, connectivity, parts_->dimension, raw.points.size() / 3, "face", set.types, set.offsets,
                 set.connectivity);
  } catch (const InputError& e) {
    throw InputError("boundary \"" + name + "\": " + e.what());
  }
  raw.boundaries.push_back(std::move(set));
  if (is_wall) parts_->walls.push_back(name);
}

void FieldBuilder::velocity(std::span<const double> u) {
  if (!parts_->nodes) throw StateError("the nodes come first (nodes)");
  checkLength("u", u.size(), 3, parts_->raw.points.size() / 3, "nodes");
  checkValues("u", u, 3, "node", detail::finite, "not finite");
  parts_->velocity.assign(u.begin(), u.end());
}

void FieldBuilder::density(std::span<const double> rho) {
  if (!parts_->nodes) throw StateError("the nodes come first (nodes)");
  checkLength("rho", rho.size(), 1, parts_->raw.points.size() / 3, "nodes");
  checkValues("rho", rho, 1, "node", detail::positive, "must be > 0 and finite");
  parts_->density.assign(rho.begin(), rho.end());
}

void FieldBuilder::outside(Outside policy, const Vec3& freestream) {
  if (policy != Outside::Stop && policy != Outside::Freestream)
    throw InputError("policy = " + std::to_string(int(policy)) + ": not stop (0) or freestream (1)");
  detail::checkVec3("freestream", freestream.data());
  parts_->flow.outside = policy == Outside::Freestream ? mesh::OutsidePolicy::Freestream : mesh::OutsidePolicy::Stop;
  parts_->flow.freestream = freestream;
}

Field FieldBuilder::build() const {
  const Parts& p = *parts_;
  if (!p.nodes) throw StateError("no nodes (nodes)");
  if (!p.cells) throw StateError("no cells (cells)");
  if (p.velocity.empty()) throw StateError("no velocity (velocity)");
  mesh::RawMesh raw = p.raw;
  raw.point_data["U"] = mesh::Field{3, p.velocity};
  mesh::MeshOptions mo;
  mo.velocity = {"U"};
  if (!p.density.empty()) {
    raw.point_data["rho"] = mesh::Field{1, p.density};
    mo.density = "rho";
  }
  mo.walls = p.walls;
  mo.default_walls = false;  // the host says which boundaries are walls
  mo.warn_fast_nodes = false;
  Field f;
  f.setMesh(std::make_unique<mesh::MeshFlowField>(mesh::buildMesh(raw, mo), p.flow));
  return f;
}

}  // namespace icetraj::api

// The case-file parser (docs/case_files.md): the names of each choice, YAML access that keeps
// every value's key path and line for messages, then one function per section of the file, in
// the order parseSections() calls them. The numeric-key registry is numeric_keys.cpp, the
// fragment shapes shapes.cpp and the JSON echo case_json.cpp.
#include "io/case/case_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include "io/case/detail/case_overrides.hpp"
#include "io/case/detail/numeric_keys.hpp"
#include "io/case/detail/shapes.hpp"
#include "io/common/number_text.hpp"
#include "kernel/error.hpp"
#include "kernel/vec3.hpp"

namespace icetraj::io {

namespace {

using namespace dims;
using kernel::AeroModel;
using kernel::dot;
using kernel::Model;
using kernel::norm;
using Keys = std::initializer_list<std::string_view>;

constexpr double kDeg = std::numbers::pi / 180.0;

// ---------------------------------------------------------------------------------------------
// Names as the case file spells them: one table per choice, which the parser reads (readChoice)
// and toString writes (the JSON echo, messages). The order is the one error messages list.
// ---------------------------------------------------------------------------------------------

template <class E>
struct Choice {
  std::string_view name;
  E value;
};

constexpr std::array<Choice<Model>, 3> kModels{{{"3dof", Model::Dof3}, {"4dof", Model::Dof4}, {"6dof", Model::Dof6}}};
constexpr std::array<Choice<UnitSystem>, 2> kUnitSystems{{{"si", UnitSystem::SI}, {"us", UnitSystem::US}}};
constexpr std::array<Choice<FlowfieldType>, 3> kFlowfieldTypes{
    {{"uniform", FlowfieldType::Uniform}, {"mesh", FlowfieldType::Mesh}, {"analytic", FlowfieldType::Analytic}}};
constexpr std::array<Choice<AnalyticKind>, 2> kAnalyticKinds{
    {{"cylinder", AnalyticKind::Cylinder}, {"sphere", AnalyticKind::Sphere}}};
constexpr std::array<Choice<FieldLocation>, 3> kFieldLocations{
    {{"point", FieldLocation::Point}, {"cell", FieldLocation::Cell}, {"auto", FieldLocation::Auto}}};
constexpr std::array<Choice<AeroModel>, 6> kAeroModels{{{"flat_plate_empirical", AeroModel::FlatPlateEmpirical},
                                                        {"table", AeroModel::Table},
                                                        {"table6", AeroModel::Table6},
                                                        {"flat_plate_6dof", AeroModel::FlatPlate6Dof},
                                                        {"sphere_drag", AeroModel::SphereDrag},
                                                        {"none", AeroModel::None}}};
constexpr std::array<Choice<TargetShape>, 3> kTargetShapes{
    {{"circle", TargetShape::Circle}, {"rectangle", TargetShape::Rectangle}, {"polygon", TargetShape::Polygon}}};
constexpr std::array<Choice<DistKind>, 5> kDistributions{{{"uniform", DistKind::Uniform},
                                                          {"normal", DistKind::Normal},
                                                          {"truncated_normal", DistKind::TruncatedNormal},
                                                          {"lognormal", DistKind::Lognormal},
                                                          {"choice", DistKind::Choice}}};

/// The value named `name` in `choices`, or nullptr.
template <class E, std::size_t N>
const E* findChoice(const std::array<Choice<E>, N>& choices, std::string_view name) {
  for (const auto& c : choices)
    if (c.name == name) return &c.value;
  return nullptr;
}

/// The name of `value` in `choices` ("?" for a value outside the enum).
template <class E, std::size_t N>
std::string_view nameOf(const std::array<Choice<E>, N>& choices, E value) {
  for (const auto& c : choices)
    if (c.value == value) return c.name;
  return "?";
}

// ---------------------------------------------------------------------------------------------
// YAML access with key paths and lines
// ---------------------------------------------------------------------------------------------

struct FileRef {
  std::string key;
  std::string path;
  int line;
};

struct Ctx {
  std::string file;
  std::filesystem::path dir;
  UnitSystem units = UnitSystem::SI;
  Model model = Model::Dof3;
  std::vector<FileRef> files;
  std::vector<detail::OverrideSite> overrides;  // what each CaseOverride set
};

/// Where the value at `path` came from: the override that set it, or the file and line.
SourceLoc sourceOf(const Ctx& ctx, std::string_view path, int line) {
  if (const detail::OverrideSite* o = detail::overrideAt(ctx.overrides, path)) return SourceLoc{o->label, 0, 0};
  return SourceLoc{ctx.file, line, 0};
}

[[noreturn]] void fail(const Ctx& ctx, std::string_view path, int line, const std::string& what) {
  std::string msg;
  if (!path.empty()) {
    msg += path;
    msg += ": ";
  }
  msg += what;
  msg += " (";
  msg += sourceOf(ctx, path, line).str();
  msg += ")";
  throw InputError(msg);
}

/// A value of the file with its key path and the best line to report.
struct Val {
  YAML::Node node;  // may be null (an absent section is a null Val)
  std::string path;
  int line = 0;      // 1-based line of the value (of the key when the value is empty)
  int key_line = 0;  // 1-based line of the key
};

int lineOf(const YAML::Node& n, int fallback) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : fallback;
}

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar: return "\"" + n.Scalar() + "\"";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "nothing";
  }
}

std::string join(const std::vector<std::string_view>& v, std::string_view sep = ", ") {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += sep;
    s += v[i];
  }
  return s;
}

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string suggestion(std::string_view key, const std::vector<std::string_view>& valid) {
  std::string_view best;
  std::size_t bestd = 3;
  for (std::string_view v : valid) {
    const std::size_t d = editDistance(key, v);
    if (d < bestd) {
      bestd = d;
      best = v;
    }
  }
  if (best.empty() || bestd * 2 >= std::max<std::size_t>(key.size(), 2)) return {};
  return "did you mean \"" + std::string(best) + "\"? ";
}

/// A mapping of the file, its keys checked for duplicates. A null node is an empty mapping.
class MapView {
 public:
  MapView(const Ctx& ctx, const Val& v) : ctx_(ctx), path_(v.path), line_(v.key_line > 0 ? v.key_line : v.line) {
    if (!v.node || v.node.IsNull()) return;
    if (!v.node.IsMap()) fail(ctx, v.path, v.line, "expected a mapping (key: value), got " + describe(v.node));
    for (const auto& kv : v.node) {
      const YAML::Node k = kv.first;  // copies: the iterator's value is a temporary
      const YAML::Node value = kv.second;
      const int kl = lineOf(k, v.line);
      if (!k.IsScalar()) fail(ctx, v.path, kl, "expected a key name, got " + describe(k));
      const std::string key = k.Scalar();
      const std::string path = v.path.empty() ? key : v.path + "." + key;
      for (const auto& e : entries_)
        if (e.first == key)
          fail(ctx, path, kl, "duplicate key (first given at line " + std::to_string(e.second.key_line) + ")");
      entries_.emplace_back(key, Val{value, path, value.IsNull() ? kl : lineOf(value, kl), kl});
    }
  }

  const Val* find(std::string_view key) const {
    for (const auto& e : entries_)
      if (e.first == key) return &e.second;
    return nullptr;
  }
  bool has(std::string_view key) const { return find(key) != nullptr; }
  std::string childPath(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  int line() const { return line_; }
  const std::vector<std::pair<std::string, Val>>& entries() const { return entries_; }

  const Val& require(std::string_view key, const std::string& hint = {}) const {
    if (const Val* v = find(key)) return *v;
    fail(ctx_, childPath(key), line_, "required key is missing" + (hint.empty() ? "" : " (" + hint + ")"));
  }

  /// Rejects keys not in `keys`.
  void allowOnly(Keys keys) const { allowOnly(std::vector<std::string_view>(keys)); }
  void allowOnly(const std::vector<std::string_view>& valid) const {
    for (const auto& [k, v] : entries_)
      if (std::find(valid.begin(), valid.end(), k) == valid.end())
        fail(ctx_, v.path, v.key_line, "unknown key; " + suggestion(k, valid) + "valid keys: " + join(valid));
  }

  /// Rejects keys (known ones, after allowOnly) that are not in `keys`, which apply to `what`.
  void applicable(const std::vector<std::string_view>& keys, const std::string& what) const {
    for (const auto& [k, v] : entries_)
      if (std::find(keys.begin(), keys.end(), k) == keys.end())
        fail(ctx_, v.path, v.key_line, "does not apply to " + what + " (it takes: " + join(keys) + ")");
  }

 private:
  const Ctx& ctx_;
  std::string path_;
  int line_;
  std::vector<std::pair<std::string, Val>> entries_;
};

Val absent(std::string path, int line) { return Val{YAML::Node(YAML::NodeType::Null), std::move(path), line, line}; }

Val element(const Val& seq, std::size_t i) {
  const YAML::Node e = seq.node[i];
  return Val{e, seq.path + "[" + std::to_string(i) + "]", lineOf(e, seq.line), lineOf(e, seq.line)};
}

const std::string& scalar(const Ctx& ctx, const Val& v, const std::string& expected) {
  if (!v.node.IsScalar()) fail(ctx, v.path, v.line, "expected " + expected + ", got " + describe(v.node));
  return v.node.Scalar();
}

std::string readString(const Ctx& ctx, const Val& v, const std::string& expected = "a string") {
  const std::string& s = scalar(ctx, v, expected);
  if (s.empty()) fail(ctx, v.path, v.line, "expected " + expected + ", got an empty string");
  return s;
}

bool readBool(const Ctx& ctx, const Val& v) {
  std::string s = scalar(ctx, v, "true or false");
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (s == "true" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "no" || s == "off") return false;
  fail(ctx, v.path, v.line, "expected true or false, got " + describe(v.node));
}

double readQuantity(const Ctx& ctx, const Val& v, Dimension d, bool difference = false) {
  const std::string& text = scalar(ctx, v, dimensionName(d));
  try {
    return quantityToSI(text, d, ctx.units, difference);
  } catch (const InputError& e) {
    fail(ctx, v.path, v.line, e.what());
  }
}

void checkRange(const Ctx& ctx, const Val& v, double x, Range r) {
  if (r == Range::Positive && !(x > 0)) fail(ctx, v.path, v.line, "must be > 0, got " + describe(v.node));
  if (r == Range::NonNegative && !(x >= 0)) fail(ctx, v.path, v.line, "must be >= 0, got " + describe(v.node));
}

double readQuantity(const Ctx& ctx, const Val& v, Dimension d, Range r) {
  const double x = readQuantity(ctx, v, d);
  checkRange(ctx, v, x, r);
  return x;
}

const char* countWord(std::size_t n) {
  static const char* kWords[] = {"0", "1", "2", "3", "4", "5", "6", "7", "8", "9"};
  return n < 10 ? kWords[n] : "n";
}

std::vector<double> readList(const Ctx& ctx, const Val& v, Dimension d, std::size_t n, const std::string& form,
                             Range r = Range::Any) {
  const std::string expected = form + " (" + countWord(n) + " values, each " + dimensionName(d) + ")";
  if (!v.node.IsSequence()) fail(ctx, v.path, v.line, "expected " + expected + ", got " + describe(v.node));
  if (v.node.size() != n)
    fail(ctx, v.path, v.line, "expected " + expected + ", got " + std::to_string(v.node.size()) + " values");
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = readQuantity(ctx, element(v, i), d, r);
  return out;
}

Vec3 readVec3(const Ctx& ctx, const Val& v, Dimension d, Range r = Range::Any) {
  const std::vector<double> x = readList(ctx, v, d, 3, "[x, y, z]", r);
  return {x[0], x[1], x[2]};
}

std::int64_t readInt(const Ctx& ctx, const Val& v, std::int64_t lo, std::int64_t hi) {
  const std::string& s = scalar(ctx, v, "an integer");
  std::int64_t n = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), n);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    // Also accept an integral number written as a float ("6e4").
    double x = 0;
    const auto rd = std::from_chars(s.data(), s.data() + s.size(), x);
    if (rd.ec != std::errc() || rd.ptr != s.data() + s.size() || x != std::floor(x) || std::abs(x) > 9.0e15)
      fail(ctx, v.path, v.line, "expected an integer, got " + describe(v.node));
    n = static_cast<std::int64_t>(x);
  }
  if (n < lo) fail(ctx, v.path, v.line, "must be >= " + std::to_string(lo) + ", got " + describe(v.node));
  if (n > hi) fail(ctx, v.path, v.line, "must be <= " + std::to_string(hi) + ", got " + describe(v.node));
  return n;
}

std::uint64_t readUInt64(const Ctx& ctx, const Val& v) {
  const std::string& s = scalar(ctx, v, "a non-negative integer");
  std::uint64_t n = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), n);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    return static_cast<std::uint64_t>(readInt(ctx, v, 0, std::numeric_limits<std::int64_t>::max()));
  return n;
}

template <class E, std::size_t N>
std::vector<std::string_view> namesOf(const std::array<Choice<E>, N>& choices) {
  std::vector<std::string_view> names;
  for (const auto& c : choices) names.push_back(c.name);
  return names;
}

template <class E, std::size_t N>
E readChoice(const Ctx& ctx, const Val& v, const std::array<Choice<E>, N>& choices, const std::string& what) {
  const std::vector<std::string_view> names = namesOf(choices);
  const std::string& s = scalar(ctx, v, what + " (" + join(names, " | ") + ")");
  if (const E* e = findChoice(choices, s)) return *e;
  fail(ctx, v.path, v.line, "unknown " + what + " \"" + s + "\" (valid: " + join(names) + ")");
}

std::string resolvePath(const Ctx& ctx, const std::string& p) {
  const std::filesystem::path fp(p);
  if (fp.is_absolute() || ctx.dir.empty()) return fp.lexically_normal().string();
  return (ctx.dir / fp).lexically_normal().string();
}

std::string readPath(Ctx& ctx, const Val& v) {
  std::string p = resolvePath(ctx, readString(ctx, v, "a file path"));
  ctx.files.push_back({v.path, p, v.line});
  return p;
}

// Numbers in error messages: six significant digits, which a reader takes in at a glance (the
// files icetraj writes use the round-trip form of io/common/number_text.hpp).
std::string fmtNum(double x) { return messageNumber(x); }
std::string fmtVec(const Vec3& v) { return messageVector(v); }

// ---------------------------------------------------------------------------------------------
// Sections
// ---------------------------------------------------------------------------------------------

std::string_view modelName(Model m) { return kernel::toString(m); }

void parseAtmosphere(const Ctx& ctx, const Val& v, Case& c) {
  const MapView m(ctx, v);
  m.allowOnly({"pressure_altitude", "temperature", "density"});
  if (const Val* p = m.find("pressure_altitude")) {
    c.pressure_altitude = readQuantity(ctx, *p, kLength);
    // The range kernel::isaAtmosphere models (troposphere and the lower stratosphere): checked here
    // so that the error names the case file's line.
    if (!(c.pressure_altitude >= -610.0 && c.pressure_altitude <= 20000.0))
      fail(ctx, p->path, p->line, "must be within -610 m to 20 km (the ISA model's range), got " + describe(p->node));
  }
  if (const Val* p = m.find("temperature")) {
    const double t = readQuantity(ctx, *p, kTemperature);
    if (!(t > 0)) fail(ctx, p->path, p->line, "must be above absolute zero, got " + describe(p->node));
    c.temperature = t;
  }
  if (const Val* p = m.find("density")) c.density = readQuantity(ctx, *p, kDensity, Range::Positive);
}

double readUnitScale(const Ctx& ctx, const Val& v, Dimension d) {
  const std::string s = readString(ctx, v, "a unit");
  Unit u;
  try {
    u = parseUnit(s);
  } catch (const InputError& e) {
    fail(ctx, v.path, v.line, std::string("expected a unit of ") + dimensionName(d).substr(2) + ", got \"" + s +
                                  "\" (" + e.what() + ")");
  }
  if (u.dim != d || u.offset != 0)
    fail(ctx, v.path, v.line,
         "expected a unit of " + dimensionName(d).substr(2) + ", got \"" + s + "\" (" + dimensionName(u.dim) + ")");
  return u.factor;
}

void parseFlowGenerate(Ctx& ctx, const Val& v, FlowGenerateSpec& g) {
  const MapView m(ctx, v);
  m.allowOnly({"geometry", "section", "ice", "aoa", "chord", "speed", "mach", "mesh", "lift"});
  g.enabled = true;
  g.line = v.line;
  auto word = [&](const char* key, std::initializer_list<const char*> valid, std::string& out) {
    const Val* p = m.find(key);
    if (!p) return;
    const std::string s = scalar(ctx, *p, "a name");
    std::string list;
    for (const char* w : valid) {
      if (s == w) {
        out = s;
        return;
      }
      list += (list.empty() ? "" : ", ") + std::string(w);
    }
    fail(ctx, p->path, p->line, "unknown " + std::string(key) + " \"" + s + "\" (valid: " + list + ")");
  };
  g.geometry.clear();
  m.require("geometry", "airfoil | wing");
  word("geometry", {"airfoil", "wing"}, g.geometry);
  word("section", {"naca23012", "glc305"}, g.section);
  word("ice", {"none", "glaze"}, g.ice);
  word("mesh", {"coarse", "production"}, g.mesh);
  if (g.geometry == "wing") {
    m.applicable({"geometry", "section", "ice", "speed", "mach", "mesh", "lift"}, "generate.geometry wing");
    if (!m.find("section")) g.section = "glc305";
  }
  if (const Val* p = m.find("aoa")) {
    g.aoa = readQuantity(ctx, *p, kAngle, Range::Any);
    if (std::abs(g.aoa) > 20 * kDeg) fail(ctx, p->path, p->line, "expected an angle of attack within +-20 deg (attached potential flow)");
  }
  if (const Val* p = m.find("chord")) g.chord = readQuantity(ctx, *p, kLength, Range::Positive);
  if (const Val* p = m.find("lift")) g.lift = readBool(ctx, *p);
  g.speed = readQuantity(ctx, m.require("speed", "the freestream speed along +x"), kVelocity, Range::Positive);
  if (const Val* p = m.find("mach")) {
    g.mach = readQuantity(ctx, *p, kNone, Range::NonNegative);
    if (g.mach >= 0.7) fail(ctx, p->path, p->line, "expected a Mach number below 0.7 (Prandtl-Glauert correction)");
  }
}

/// 3-DOF motion is in the x-y plane (eqs 3.29-3.35): a vector with a z component is refused at its line.
void inPlaneFor3Dof(const Ctx& ctx, const Val& p, const Case& c, const Vec3& x) {
  if (c.model == Model::Dof3 && x[2] != 0.0)
    fail(ctx, p.path + "[2]", p.line,
         "3dof moves in the x-y plane; gravity, flowfield.velocity, release.position and release.velocity must have z = 0");
}

void parseUniformFlowfield(const Ctx& ctx, const MapView& m, Case& c) {
  FlowfieldSpec& f = c.flowfield;
  m.applicable({"type", "velocity"}, "flowfield type uniform");
  if (const Val* p = m.find("velocity")) f.velocity = readVec3(ctx, *p, kVelocity), inPlaneFor3Dof(ctx, *p, c, f.velocity);
}

void parseAnalyticFlowfield(const Ctx& ctx, const MapView& m, Case& c) {
  FlowfieldSpec& f = c.flowfield;
  m.applicable({"type", "kind", "radius", "velocity", "center"}, "flowfield type analytic");
  f.analytic_kind = readChoice(ctx, m.require("kind", "cylinder | sphere"), kAnalyticKinds, "analytic flowfield kind");
  f.radius = readQuantity(ctx, m.require("radius", "a length"), kLength, Range::Positive);
  if (const Val* p = m.find("velocity")) {
    f.velocity = readVec3(ctx, *p, kVelocity);
    // The 2D potential flow about a cylinder whose axis is z has no z component.
    if (f.analytic_kind == AnalyticKind::Cylinder && f.velocity[2] != 0.0)
      fail(ctx, p->path + "[2]", p->line,
           "a cylinder's freestream must lie in the x-y plane (the cylinder's axis is z), got a z component");
  }
  if (const Val* p = m.find("center")) f.center = readVec3(ctx, *p, kLength);
}

/// flowfield.velocity of a mesh: one vector field name, or three scalar names [Ux, Uy, Uz].
std::vector<std::string> readVelocityFieldNames(const Ctx& ctx, const Val& p) {
  if (!p.node.IsSequence()) return {readString(ctx, p, "a field name (or [Ux, Uy, Uz])")};
  if (p.node.size() != 3)
    fail(ctx, p.path, p.line,
         "expected one vector field name or three scalar field names [Ux, Uy, Uz], got " +
             std::to_string(p.node.size()) + " names");
  std::vector<std::string> names;
  for (std::size_t i = 0; i < 3; ++i) names.push_back(readString(ctx, element(p, i), "a field name"));
  return names;
}

/// flowfield.transform: {scale, rotate_deg, translate}, applied to the mesh after its units.
void parseMeshTransform(const Ctx& ctx, const Val& v, MeshFlowSpec& mf) {
  const MapView t(ctx, v);
  t.allowOnly({"scale", "rotate_deg", "translate"});
  if (const Val* q = t.find("scale")) mf.transform_scale = readQuantity(ctx, *q, kNone, Range::Positive);
  if (const Val* q = t.find("rotate_deg")) {
    const Vec3 r = readVec3(ctx, *q, kAngle);
    mf.rotate_deg = {r[0] / kDeg, r[1] / kDeg, r[2] / kDeg};
  }
  if (const Val* q = t.find("translate")) mf.translate = readVec3(ctx, *q, kLength);
}

/// flowfield.outside (stop | freestream) and the freestream it then needs.
void parseMeshOutside(const Ctx& ctx, const MapView& m, MeshFlowSpec& mf) {
  if (const Val* p = m.find("outside")) {
    const std::string s = scalar(ctx, *p, "stop or freestream");
    if (s != "stop" && s != "freestream")
      fail(ctx, p->path, p->line, "unknown outside policy \"" + s + "\" (valid: stop, freestream)");
    mf.outside = s;
  }
  if (const Val* p = m.find("freestream")) {
    mf.freestream = readVec3(ctx, *p, kVelocity);
  } else if (mf.outside == "freestream") {
    fail(ctx, m.childPath("freestream"), m.find("outside")->line, "required with outside: freestream");
  }
}

/// flowfield.walls: one boundary name or a list of them (empty: every wall of the mesh).
std::vector<std::string> readWallNames(const Ctx& ctx, const Val& p) {
  if (!p.node.IsSequence()) return {readString(ctx, p, "a boundary name or a list of them")};
  std::vector<std::string> names;
  for (std::size_t i = 0; i < p.node.size(); ++i) names.push_back(readString(ctx, element(p, i), "a boundary name"));
  return names;
}

void parseMeshFlowfield(Ctx& ctx, const MapView& m, Case& c) {
  m.applicable({"type", "file", "velocity", "density", "data", "length_unit", "velocity_unit", "transform", "outside",
                "freestream", "walls", "generate"},
               "flowfield type mesh");
  MeshFlowSpec& mf = c.flowfield.mesh;
  mf.file = readPath(ctx, m.require("file", "the CFD solution"));
  if (const Val* p = m.find("velocity")) mf.velocity = readVelocityFieldNames(ctx, *p);
  if (const Val* p = m.find("density")) mf.density = readString(ctx, *p, "a field name");
  if (const Val* p = m.find("data")) mf.data = readChoice(ctx, *p, kFieldLocations, "field location");
  if (const Val* p = m.find("length_unit")) mf.length_scale = readUnitScale(ctx, *p, kLength);
  if (const Val* p = m.find("velocity_unit")) mf.velocity_scale = readUnitScale(ctx, *p, kVelocity);
  if (const Val* p = m.find("transform")) parseMeshTransform(ctx, *p, mf);
  parseMeshOutside(ctx, m, mf);
  if (const Val* p = m.find("walls")) mf.walls = readWallNames(ctx, *p);
  if (const Val* p = m.find("generate")) {
    parseFlowGenerate(ctx, *p, mf.generate);
    ctx.files.pop_back();  // `file` is made on first use: it need not exist yet
  }
}

void parseFlowfield(Ctx& ctx, const Val& v, Case& c) {
  const MapView m(ctx, v);
  m.allowOnly({"type", "velocity", "kind", "radius", "center", "file", "density", "data", "length_unit",
               "velocity_unit", "transform", "outside", "freestream", "walls", "generate"});
  c.flowfield.type = readChoice(ctx, m.require("type", "uniform | mesh | analytic"), kFlowfieldTypes, "flowfield type");
  switch (c.flowfield.type) {
    case FlowfieldType::Uniform: parseUniformFlowfield(ctx, m, c); break;
    case FlowfieldType::Analytic: parseAnalyticFlowfield(ctx, m, c); break;
    case FlowfieldType::Mesh: parseMeshFlowfield(ctx, m, c); break;
  }
}

void parseInertia(const Ctx& ctx, const Val& v, FragmentSpec& fr) {
  std::array<double, 9> I{};
  const std::string form = "[Ixx, Iyy, Izz] (principal moments) or a 3x3 [[..], [..], [..]]";
  if (!v.node.IsSequence() || v.node.size() != 3)
    fail(ctx, v.path, v.line, "expected " + form + ", got " + describe(v.node));
  if (v.node[0].IsSequence()) {
    for (std::size_t i = 0; i < 3; ++i) {
      const std::vector<double> row = readList(ctx, element(v, i), kInertia, 3, "a row [., ., .]");
      for (std::size_t j = 0; j < 3; ++j) I[3 * i + j] = row[j];
    }
    double scale = 0;
    for (double x : I) scale = std::max(scale, std::abs(x));
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j)
        if (std::abs(I[3 * i + j] - I[3 * j + i]) > 1e-9 * scale)
          fail(ctx, v.path, v.line,
               "the inertia matrix must be symmetric: [" + std::to_string(i) + "][" + std::to_string(j) +
                   "] = " + fmtNum(I[3 * i + j]) + " but [" + std::to_string(j) + "][" + std::to_string(i) +
                   "] = " + fmtNum(I[3 * j + i]));
    for (int i = 0; i < 3; ++i)
      if (!(I[4 * i] > 0))
        fail(ctx, v.path, v.line, "diagonal element [" + std::to_string(i) + "][" + std::to_string(i) + "] must be > 0");
  } else {
    const std::vector<double> d = readList(ctx, v, kInertia, 3, "[Ixx, Iyy, Izz]", Range::Positive);
    I[0] = d[0];
    I[4] = d[1];
    I[8] = d[2];
  }
  // Any rigid body: each moment of inertia is at most the sum of the other two.
  const double a = I[0], b = I[4], cc = I[8];
  const double tol = 1e-6 * (a + b + cc);
  if (a > b + cc + tol || b > a + cc + tol || cc > a + b + tol)
    fail(ctx, v.path, v.line,
         "not a rigid body's inertia: each of Ixx, Iyy, Izz must be at most the sum of the other two (got " +
             fmtNum(a) + ", " + fmtNum(b) + ", " + fmtNum(cc) + " kg m^2)");
  fr.inertia = I;
}

void parseFragment(Ctx& ctx, const Val& v, Case& c) {
  const MapView m(ctx, v);
  m.allowOnly({"shape", "length", "breadth", "thickness", "diameter", "file", "scale", "density", "mass", "inertia",
               "reference_area", "reference_length"});
  FragmentSpec& fr = c.fragment;
  if (const Val* p = m.find("shape")) {
    std::vector<std::string_view> names;
    for (const ShapeInfo& i : shapeTable()) names.push_back(i.name);
    const std::string& s = scalar(ctx, *p, "a shape (" + join(names, " | ") + ")");
    bool found = false;
    for (const ShapeInfo& i : shapeTable())
      if (i.name == s) {
        fr.shape = i.shape;
        found = true;
      }
    if (!found) fail(ctx, p->path, p->line, "unknown shape \"" + s + "\" (valid: " + join(names) + ")");
  }
  const ShapeInfo& info = shapeInfo(fr.shape);
  std::vector<std::string_view> takes = {"shape"};
  takes.insert(takes.end(), info.required.begin(), info.required.end());
  takes.insert(takes.end(), info.optional.begin(), info.optional.end());
  for (std::string_view k : {"density", "mass", "inertia", "reference_area", "reference_length"}) takes.push_back(k);
  m.applicable(takes, "shape " + std::string(info.name));
  const int shape_line = m.has("shape") ? m.find("shape")->line : m.line();
  for (std::string_view k : info.required) {
    const std::string hint = "shape " + std::string(info.name) + " needs " + join(info.required);
    if (!m.has(k)) fail(ctx, m.childPath(k), shape_line, "required key is missing (" + hint + ")");
  }
  if (const Val* p = m.find("length")) fr.length = readQuantity(ctx, *p, kLength, Range::Positive);
  if (const Val* p = m.find("breadth")) fr.breadth = readQuantity(ctx, *p, kLength, Range::Positive);
  if (const Val* p = m.find("thickness")) fr.thickness = readQuantity(ctx, *p, kLength, Range::Positive);
  if (const Val* p = m.find("diameter")) fr.diameter = readQuantity(ctx, *p, kLength, Range::Positive);
  if (const Val* p = m.find("file")) fr.file = readPath(ctx, *p);
  if (const Val* p = m.find("scale")) fr.mesh_scale = readQuantity(ctx, *p, kLength, Range::Positive);
  if (const Val* p = m.find("density")) fr.density = readQuantity(ctx, *p, kDensity, Range::Positive);
  if (const Val* p = m.find("mass")) fr.mass = readQuantity(ctx, *p, kMass, Range::Positive);
  if (const Val* p = m.find("inertia")) parseInertia(ctx, *p, fr);
  if (const Val* p = m.find("reference_area")) fr.reference_area = readQuantity(ctx, *p, kArea, Range::Positive);
  if (const Val* p = m.find("reference_length"))
    fr.reference_length = readQuantity(ctx, *p, kLength, Range::Positive);
  if ((fr.shape == Shape::SemicircularShell || fr.shape == Shape::HemisphericalShell) &&
      fr.thickness > 0.5 * fr.diameter) {
    const Val* p = m.find("thickness");
    fail(ctx, p->path, p->line, "a shell's wall thickness must not exceed its outer radius (diameter / 2)");
  }
}

void parseAero(Ctx& ctx, const Val& v, Case& c) {
  const MapView m(ctx, v);
  m.allowOnly({"model", "table", "damping", "lift_factor", "drag_factor", "side_force_coefficient",
               "drag_coefficient", "fold_symmetry"});
  AeroSpec& a = c.aero;
  const Val& mv = m.require("model", "flat_plate_empirical | table | table6 | flat_plate_6dof | sphere_drag | none");
  a.model = readChoice(ctx, mv, kAeroModels, "aero model");
  const std::string name(kernel::toString(a.model));
  const bool six = c.model == Model::Dof6;
  if (six && (a.model == AeroModel::FlatPlateEmpirical || a.model == AeroModel::Table))
    fail(ctx, mv.path, mv.line,
         name + " is a 3dof/4dof model; with model 6dof use flat_plate_6dof, table6, sphere_drag or none");
  if (!six && (a.model == AeroModel::FlatPlate6Dof || a.model == AeroModel::Table6))
    fail(ctx, mv.path, mv.line,
         name + " needs model 6dof (the case says " + std::string(modelName(c.model)) +
             "); use flat_plate_empirical, table, sphere_drag or none");
  const bool tabled = a.model == AeroModel::Table || a.model == AeroModel::Table6;
  if (const Val* p = m.find("table")) {
    if (!tabled) fail(ctx, p->path, p->key_line, "applies only to aero.model table or table6 (this is " + name + ")");
    a.table = readPath(ctx, *p);
  } else if (tabled) {
    fail(ctx, m.childPath("table"), mv.line, "required for aero.model " + name + " (a CSV file of coefficients)");
  }
  if (const Val* p = m.find("fold_symmetry")) {
    if (a.model != AeroModel::Table6) fail(ctx, p->path, p->key_line, "applies only to aero.model table6");
    a.table6_fold = readBool(ctx, *p);
  }
  if (const Val* p = m.find("drag_coefficient")) {
    if (a.model != AeroModel::SphereDrag) fail(ctx, p->path, p->key_line, "applies only to aero.model sphere_drag");
    a.drag_coefficient = readQuantity(ctx, *p, kNone, Range::NonNegative);
  }
  if (const Val* p = m.find("side_force_coefficient")) {
    if (c.model != Model::Dof4)
      fail(ctx, p->path, p->key_line,
           "applies only to model 4dof (the case says " + std::string(modelName(c.model)) + ")");
    a.side_force_coefficient = readQuantity(ctx, *p, kNone, Range::NonNegative);
  }
  if (const Val* p = m.find("damping")) {
    if (p->node.IsSequence()) {
      if (!six)
        fail(ctx, p->path, p->line,
             "a " + std::string(modelName(c.model)) + " case takes one damping value (about z), got a list");
      a.damping = readVec3(ctx, *p, kDamping, Range::NonNegative);
      a.damping_per_axis = true;
    } else {
      const double d = readQuantity(ctx, *p, kDamping, Range::NonNegative);
      a.damping = {d, d, d};
      a.damping_per_axis = false;
    }
  }
  if (const Val* p = m.find("lift_factor")) a.lift_factor = readQuantity(ctx, *p, kNone, Range::NonNegative);
  if (const Val* p = m.find("drag_factor")) a.drag_factor = readQuantity(ctx, *p, kNone, Range::NonNegative);
}

/// A list of at least `min` points [x, y, z] (length, the case's unit), in the x-y plane for 3dof.
std::vector<Vec3> readPoints(const Ctx& ctx, const Val& v, const Case& c, std::size_t min) {
  if (!v.node.IsSequence() || v.node.size() < min)
    fail(ctx, v.path, v.line, "expected a list of at least " + std::to_string(min) + " points [x, y, z], got " +
                                  (v.node.IsSequence() ? std::to_string(v.node.size()) + " points" : describe(v.node)));
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < v.node.size(); ++i) {
    const Val e = element(v, i);
    pts.push_back(readVec3(ctx, e, kLength));
    inPlaneFor3Dof(ctx, e, c, pts.back());
  }
  return pts;
}

/// release.region's shape: exactly one of segment, polyline, rectangle, disk, boundary.
void parseRegionShape(const Ctx& ctx, const MapView& m, const Case& c, ReleaseRegion& r) {
  static constexpr std::array<Choice<RegionKind>, 5> kKinds{{{"segment", RegionKind::Segment},
                                                             {"polyline", RegionKind::Polyline},
                                                             {"rectangle", RegionKind::Rectangle},
                                                             {"disk", RegionKind::Disk},
                                                             {"boundary", RegionKind::Boundary}}};
  const Val* shape = nullptr;
  for (const auto& k : kKinds)
    if (const Val* p = m.find(k.name)) {
      if (shape) fail(ctx, p->path, p->key_line, "give one region shape (" + join(namesOf(kKinds), " | ") + "), got two");
      shape = p, r.kind = k.value;
    }
  if (!shape) fail(ctx, m.childPath("segment"), m.line(), "a region needs one shape: " + join(namesOf(kKinds), " | "));
  if (r.kind == RegionKind::Segment || r.kind == RegionKind::Polyline) {
    r.points = readPoints(ctx, *shape, c, 2);
    if (r.kind == RegionKind::Segment && r.points.size() != 2)
      fail(ctx, shape->path, shape->line, "a segment takes two points [A, B] (a polyline takes more)");
  } else if (r.kind == RegionKind::Rectangle || r.kind == RegionKind::Disk) {
    const MapView g(ctx, *shape);
    const bool rect = r.kind == RegionKind::Rectangle;
    g.allowOnly(rect ? Keys{"center", "u", "v"} : Keys{"center", "normal", "radius"});
    r.center = readVec3(ctx, g.require("center"), kLength);
    if (rect) {
      r.u = readVec3(ctx, g.require("u", "half-edge vector"), kLength);
      r.v = readVec3(ctx, g.require("v", "half-edge vector"), kLength);
    } else {
      r.normal = readVec3(ctx, g.require("normal"), kNone);
      r.radius = readQuantity(ctx, g.require("radius"), kLength, Range::NonNegative);
    }
  } else {
    if (c.flowfield.type != FlowfieldType::Mesh)
      fail(ctx, shape->path, shape->line, "a boundary region needs flowfield.type: mesh (this case's is " +
                                              std::string(toString(c.flowfield.type)) + ")");
    r.boundary = readString(ctx, *shape, "a boundary name of the mesh");
    r.boundary_line = shape->line;
    if (const Val* b = m.find("box")) {
      const MapView bm(ctx, *b);
      bm.allowOnly({"min", "max"});
      r.box = std::array<Vec3, 2>{readVec3(ctx, bm.require("min"), kLength), readVec3(ctx, bm.require("max"), kLength)};
      r.box_line = b->line;
    }
  }
}

/// release.region (docs/case_files.md): a shape and the options standoff, normal, orientation,
/// velocity_frame; checked for zero length or area and for options the shape cannot serve.
void parseReleaseRegion(const Ctx& ctx, const Val& v, Case& c) {
  const MapView m(ctx, v);
  m.allowOnly({"segment", "polyline", "rectangle", "disk", "boundary", "box", "normal", "standoff", "orientation",
               "velocity_frame"});
  ReleaseRegion r;
  r.line = v.key_line;
  parseRegionShape(ctx, m, c, r);
  const bool line_shape = r.kind == RegionKind::Segment || r.kind == RegionKind::Polyline;
  if (const Val* p = m.find("box"); p && r.kind != RegionKind::Boundary)
    fail(ctx, p->path, p->key_line, "applies to a boundary region only");
  if (const Val* p = m.find("normal")) {
    if (!line_shape) fail(ctx, p->path, p->key_line, "applies to a segment or polyline (a disk gives disk.normal)");
    r.normal = readVec3(ctx, *p, kNone);
  }
  if (const std::string why = regionGeometryProblem(r); !why.empty()) fail(ctx, "", v.line, why);
  if (r.normal) r.normal = kernel::unit(*r.normal);
  const auto surfaceOption = [&](const char* key) {
    const Val* p = m.find(key);
    if (!p) return false;
    const std::string s = scalar(ctx, *p, "surface or airplane");
    if (s != "surface" && s != "airplane") fail(ctx, p->path, p->line, "expected surface or airplane, got " + describe(p->node));
    return s == "surface";
  };
  r.orientation_surface = surfaceOption("orientation");
  r.velocity_surface = surfaceOption("velocity_frame");
  if (const Val* p = m.find("standoff")) r.standoff = readQuantity(ctx, *p, kLength);
  const bool planar = c.model == Model::Dof3;
  if ((r.standoff != 0 || r.orientation_surface || r.velocity_surface) && !regionHasNormal(r, planar))
    fail(ctx, m.childPath("normal"), v.line,
         "standoff, orientation: surface and velocity_frame: surface need the region's normal: give normal: [x, y, z] "
         "for a segment or polyline outside a 3dof case");
  const bool out_of_plane = r.kind == RegionKind::Rectangle || r.kind == RegionKind::Disk;
  if (planar && out_of_plane && (r.standoff != 0 || r.orientation_surface || r.velocity_surface))
    fail(ctx, v.path, v.line, "3dof moves in the x-y plane: a " + std::string(toString(r.kind)) +
                                  "'s normal is along z, so standoff and the surface options do not apply");
  if (planar && r.kind == RegionKind::Rectangle && (r.u[2] != 0 || r.v[2] != 0 || r.center[2] != 0))
    fail(ctx, v.path, v.line, "3dof moves in the x-y plane: the rectangle must lie in it (z = 0)");
  if (planar && r.kind == RegionKind::Disk) fail(ctx, v.path, v.line, "a disk region is not in the x-y plane of a 3dof case");
  c.release.region = std::move(r);
}

void parseRelease(const Ctx& ctx, const Val& v, Case& c) {
  const MapView m(ctx, v);
  m.allowOnly({"position", "region", "orientation", "velocity", "angular_velocity"});
  if (const Val* rg = m.find("region")) {
    if (const Val* p = m.find("position"))
      fail(ctx, rg->path, rg->key_line,
           "give release.position or release.region, not both (position is at line " + std::to_string(p->key_line) + ")");
    parseReleaseRegion(ctx, *rg, c);
  }
  ReleaseSpec& r = c.release;
  const bool six = c.model == Model::Dof6;
  const std::string model(modelName(c.model));
  if (const Val* p = m.find("position")) r.position = readVec3(ctx, *p, kLength), inPlaneFor3Dof(ctx, *p, c, r.position);
  if (const Val* p = m.find("velocity")) r.velocity = readVec3(ctx, *p, kVelocity), inPlaneFor3Dof(ctx, *p, c, r.velocity);
  if (const Val* p = m.find("orientation")) {
    if (six) {
      if (!p->node.IsMap())
        fail(ctx, p->path, p->line,
             "a 6dof case takes {euler: [psi, theta, phi]} or {quaternion: [q1, q2, q3, q4]}, got " +
                 describe(p->node));
      const MapView o(ctx, *p);
      o.allowOnly({"euler", "quaternion"});
      if (o.entries().size() != 1)
        fail(ctx, p->path, p->line, "give exactly one of euler: [psi, theta, phi] or quaternion: [q1, q2, q3, q4]");
      if (const Val* e = o.find("euler")) {
        const std::vector<double> x = readList(ctx, *e, kAngle, 3, "[psi, theta, phi]");
        r.euler = Vec3{x[0], x[1], x[2]};
      } else {
        const Val* q = o.find("quaternion");
        const std::vector<double> x = readList(ctx, *q, kNone, 4, "[q1, q2, q3, q4] (scalar first)");
        const double n = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]);
        if (!(n > 1e-12)) fail(ctx, q->path, q->line, "the quaternion must not be zero");
        r.quaternion = kernel::Quat{x[0] / n, x[1] / n, x[2] / n, x[3] / n};
      }
    } else {
      if (p->node.IsMap() || p->node.IsSequence())
        fail(ctx, p->path, p->line,
             "a " + model + " case takes one angle (delta, about z), got " + describe(p->node) +
                 " (euler/quaternion are for model 6dof)");
      r.orientation = readQuantity(ctx, *p, kAngle);
    }
  }
  if (six && !r.euler && !r.quaternion) r.euler = Vec3{0, 0, 0};
  if (const Val* p = m.find("angular_velocity")) {
    if (six) {
      if (!p->node.IsSequence())
        fail(ctx, p->path, p->line, "a 6dof case takes body rates [P, Q, R], got " + describe(p->node));
      r.body_rates = readVec3(ctx, *p, kAngularVelocity);
    } else {
      if (!p->node.IsScalar())
        fail(ctx, p->path, p->line, "a " + model + " case takes one rate d(delta)/dt, got " + describe(p->node));
      r.angular_velocity = readQuantity(ctx, *p, kAngularVelocity);
    }
  }
}

void parseIntegration(const Ctx& ctx, const Val& v, Case& c) {
  const MapView m(ctx, v);
  m.allowOnly({"method", "dt", "t_max"});
  IntegrationSpec& in = c.integration;
  if (const Val* p = m.find("method")) {
    const std::string s = scalar(ctx, *p, "an integration method (rk4)");
    if (s != "rk4") fail(ctx, p->path, p->line, "unknown integration method \"" + s + "\" (valid: rk4)");
    in.method = s;
  }
  if (const Val* p = m.find("dt")) in.dt = readQuantity(ctx, *p, kTime, Range::Positive);
  if (const Val* p = m.find("t_max")) in.t_max = readQuantity(ctx, *p, kTime, Range::Positive);
  if (in.dt > in.t_max) {
    const Val* p = m.find("dt") ? m.find("dt") : m.find("t_max");
    fail(ctx, p->path, p->line,
         "integration.dt (" + fmtNum(in.dt) + " s) must not exceed integration.t_max (" + fmtNum(in.t_max) + " s)");
  }
  // A trajectory without a stop plane runs to t_max: t_max 1e300 s is a run that never ends, and
  // a step count beyond 1e9 (minutes per trajectory) is a unit slip, not a study.
  if (in.t_max / in.dt > 1e9) {
    const Val* p = m.find("t_max") ? m.find("t_max") : m.find("dt");
    const int line = p ? p->line : 0;
    fail(ctx, p ? p->path : std::string("integration"), line,
         "integration.t_max / integration.dt is " + fmtNum(in.t_max / in.dt) + " steps per trajectory (at most 1e9: " +
             "check the units of dt and t_max)");
  }
}

void parseStop(Ctx& ctx, const Val& v, Case& c) {
  const MapView m(ctx, v);
  m.allowOnly({"plane", "on_impact", "impact_surfaces"});
  StopSpec& s = c.stop;
  if (const Val* p = m.find("plane")) {
    if (!p->node.IsMap())
      fail(ctx, p->path, p->line, "expected {axis: x|y|z, at: L} or {point: [...], normal: [...]}, got " +
                                      describe(p->node));
    const MapView pm(ctx, *p);
    pm.allowOnly({"axis", "at", "point", "normal"});
    StopPlaneSpec plane;
    if (pm.has("axis") || pm.has("at")) {
      for (std::string_view k : {"point", "normal"})
        if (const Val* q = pm.find(k))
          fail(ctx, q->path, q->key_line, "give either {axis, at} or {point, normal}, not both");
      const std::string& ax = scalar(ctx, pm.require("axis", "x | y | z"), "an axis (x | y | z)");
      int k = -1;
      if (ax == "x") k = 0;
      if (ax == "y") k = 1;
      if (ax == "z") k = 2;
      if (k < 0) fail(ctx, pm.find("axis")->path, pm.find("axis")->line, "unknown axis \"" + ax + "\" (valid: x, y, z)");
      plane.normal = {0, 0, 0};
      plane.normal[static_cast<std::size_t>(k)] = 1.0;
      plane.point = {0, 0, 0};
      plane.point[static_cast<std::size_t>(k)] = readQuantity(ctx, pm.require("at", "a length"), kLength);
    } else {
      plane.point = readVec3(ctx, pm.require("point", "give {axis, at} or {point, normal}"), kLength);
      const Val& nv = pm.require("normal", "give {axis, at} or {point, normal}");
      const Vec3 n = readVec3(ctx, nv, kNone);
      const double len = norm(n);
      if (!(len > 1e-12)) fail(ctx, nv.path, nv.line, "the normal must not be zero");
      plane.normal = {n[0] / len, n[1] / len, n[2] / len};
    }
    s.plane = plane;
  }
  if (const Val* p = m.find("on_impact")) s.on_impact = readBool(ctx, *p);
  if (const Val* p = m.find("impact_surfaces")) {
    // A path, coordinates in the case's length unit (ft with units: us), or {file, length_unit}.
    s.impact_surfaces_scale = ctx.units == UnitSystem::US ? 0.3048 : 1.0;
    if (p->node.IsMap()) {
      const MapView sm(ctx, *p);
      sm.allowOnly({"file", "length_unit"});
      s.impact_surfaces = readPath(ctx, sm.require("file", "a closed triangle surface (.stl or .obj)"));
      if (const Val* u = sm.find("length_unit")) s.impact_surfaces_scale = readUnitScale(ctx, *u, kLength);
    } else {
      s.impact_surfaces = readPath(ctx, *p);
    }
  }
}

void checkOnPlane(const Ctx& ctx, const Case& c, const TargetSpec& t, const std::string& path, const Vec3& x,
                  const std::string& what) {
  const StopPlaneSpec& pl = *c.stop.plane;
  const Vec3 d{x[0] - pl.point[0], x[1] - pl.point[1], x[2] - pl.point[2]};
  const double off = dot(d, pl.normal);
  const double tol = 1e-6 * std::max({1.0, norm(x), norm(pl.point)});
  if (std::abs(off) > tol)
    fail(ctx, path, t.loc.line,
         "target \"" + t.name + "\": " + what + " " + fmtVec(x) + " m is " + fmtNum(std::abs(off)) +
             " m off the stop plane (point " + fmtVec(pl.point) + " m, normal " + fmtVec(pl.normal) + ")");
}

/// A target's name for messages and columns: no commas, quotes or line breaks (CSV columns); a
/// criterion's name no dots either (its samples.csv column is "<target>.<criterion>").
std::string readColumnName(const Ctx& ctx, const Val& v, const std::string& what, std::string_view banned) {
  std::string name = readString(ctx, v, "a " + what + " name");
  if (name.find_first_of(banned) != std::string::npos)
    fail(ctx, v.path, v.line, "a " + what + " name may not contain commas, quotes" +
                                  (banned.find('.') != std::string_view::npos ? ", dots" : "") + " or line breaks");
  return name;
}

/// targets[i].criteria: [{name: NAME, <quantity>: "<op> <value> <unit>", ...}, ...] (criteria.hpp).
std::vector<CriterionSpec> parseCriteria(const Ctx& ctx, const Val& v, const std::string& target) {
  if (!v.node.IsSequence())
    fail(ctx, v.path, v.line,
         "expected a list of criteria (- {name: damaging, kinetic_energy: \">= 40 J\"}), got " + describe(v.node));
  std::vector<CriterionSpec> out;
  std::vector<std::string_view> keys{"name"};
  keys.insert(keys.end(), std::begin(kCriterionQuantityNames), std::end(kCriterionQuantityNames));
  for (std::size_t i = 0; i < v.node.size(); ++i) {
    const Val cv = element(v, i);
    const MapView m(ctx, cv);
    if (const Val* p = m.find("speed_rel"))
      fail(ctx, p->path, p->key_line,
           "the impact speed on the airplane is \"speed\" (airplane frame); samples.csv's speed_rel is the speed "
           "relative to the air");
    m.allowOnly(keys);
    CriterionSpec cs;
    cs.line = cv.line;
    cs.name = readColumnName(ctx, m.require("name", "a name for the criterion, e.g. damaging"), "criterion", ",\"\n\r.");
    for (const CriterionSpec& o : out)
      if (o.name == cs.name)
        fail(ctx, cv.path, cv.line, "target \"" + target + "\": duplicate criterion name \"" + cs.name +
                                        "\" (first at line " + std::to_string(o.line) + ")");
    for (const auto& [key, qv] : m.entries()) {
      if (key == "name") continue;
      const CriterionQuantity q = *criterionQuantityNamed(key);
      try {
        cs.conditions.push_back(parseCriterionCondition(q, scalar(ctx, qv, "a condition such as \">= 40 J\""), ctx.units));
      } catch (const InputError& e) {
        fail(ctx, qv.path, qv.line, e.what());
      }
    }
    if (cs.conditions.empty())
      fail(ctx, cv.path, cv.line, "criterion \"" + cs.name + "\" has no condition (give one or more of " +
                                      join({std::begin(kCriterionQuantityNames), std::end(kCriterionQuantityNames)}) + ")");
    out.push_back(std::move(cs));
  }
  return out;
}

void parseTargets(const Ctx& ctx, const Val& v, Case& c) {
  if (!v.node || v.node.IsNull()) return;
  if (!v.node.IsSequence())
    fail(ctx, v.path, v.line, "expected a list of targets (- name: ..., circle: {...}), got " + describe(v.node));
  if (v.node.size() > 0 && !c.stop.plane)
    fail(ctx, v.path, v.key_line, "targets need stop.plane (they are regions of the footprint plane)");
  for (std::size_t i = 0; i < v.node.size(); ++i) {
    const Val tv = element(v, i);
    const MapView m(ctx, tv);
    m.allowOnly({"name", "circle", "rectangle", "polygon", "criteria"});
    TargetSpec t;
    t.loc = sourceOf(ctx, tv.path, tv.line);
    if (const Val* p = m.find("name")) {
      t.name = readColumnName(ctx, *p, "target", ",\"\n\r");
    } else {
      t.name = "target" + std::to_string(i);
    }
    for (const TargetSpec& o : c.targets)
      if (o.name == t.name)
        fail(ctx, tv.path, tv.line,
             "duplicate target name \"" + t.name + "\" (first at line " + std::to_string(o.loc.line) + ")");
    int shapes = 0;
    for (std::string_view k : {"circle", "rectangle", "polygon"}) shapes += m.has(k) ? 1 : 0;
    if (shapes != 1)
      fail(ctx, tv.path, tv.line, "target \"" + t.name + "\": give exactly one of circle, rectangle or polygon");
    if (const Val* cv = m.find("circle")) {
      t.shape = TargetShape::Circle;
      const MapView s(ctx, *cv);
      s.allowOnly({"center", "diameter"});
      t.center = readVec3(ctx, s.require("center"), kLength);
      t.diameter = readQuantity(ctx, s.require("diameter"), kLength, Range::Positive);
      checkOnPlane(ctx, c, t, tv.path, t.center, "center");
    } else if (const Val* rv = m.find("rectangle")) {
      t.shape = TargetShape::Rectangle;
      const MapView s(ctx, *rv);
      s.allowOnly({"center", "size"});
      t.center = readVec3(ctx, s.require("center"), kLength);
      const std::vector<double> sz = readList(ctx, s.require("size", "[a, b]"), kLength, 2, "[a, b]", Range::Positive);
      t.size = {sz[0], sz[1]};
      checkOnPlane(ctx, c, t, tv.path, t.center, "center");
    } else {
      const Val* pv = m.find("polygon");
      t.shape = TargetShape::Polygon;
      const MapView s(ctx, *pv);
      s.allowOnly({"points"});
      const Val& pts = s.require("points", "[[x, y, z], ...]");
      if (!pts.node.IsSequence() || pts.node.size() < 3)
        fail(ctx, pts.path, pts.line, "expected a list of at least 3 points [[x, y, z], ...], got " +
                                          (pts.node.IsSequence() ? std::to_string(pts.node.size()) + " points"
                                                                 : describe(pts.node)));
      for (std::size_t j = 0; j < pts.node.size(); ++j) {
        t.polygon.push_back(readVec3(ctx, element(pts, j), kLength));
        checkOnPlane(ctx, c, t, tv.path, t.polygon.back(), "point " + std::to_string(j));
      }
    }
    if (const Val* p = m.find("criteria")) t.criteria = parseCriteria(ctx, *p, t.name);
    c.targets.push_back(std::move(t));
  }
}

// Why `path` (already known to numericKey) cannot be varied in this case; empty when it can.
std::string varyProblem(const Case& c, const KeyDef& k, const ParsedPath& p) {
  const std::string_view b = k.base;
  const auto starts = [&](std::string_view pre) { return b.substr(0, pre.size()) == pre; };
  const bool six = c.model == Model::Dof6;
  const std::string model(modelName(c.model));
  if (b == "release.position" && c.release.region)
    return "the case gives release.region: each sample's release point is drawn on it";
  if (starts("fragment.") && b != "fragment.density" && b != "fragment.mass" && b != "fragment.inertia" &&
      b != "fragment.reference_area" && b != "fragment.reference_length") {
    const std::string_view key = b.substr(9);
    if (!shapeTakes(c.fragment.shape, key))
      return "does not apply to shape " + std::string(toString(c.fragment.shape));
  }
  if (b == "fragment.inertia") {
    if (!c.fragment.inertia) return "give fragment.inertia in the case to vary its elements";
    if (p.rank == 2 && p.idx[0] != p.idx[1])
      return "an off-diagonal element cannot be varied alone (the matrix must stay symmetric)";
  }
  if (b == "flowfield.velocity" && c.flowfield.type == FlowfieldType::Mesh)
    return "does not apply to flowfield type mesh";
  if ((b == "flowfield.center" || b == "flowfield.radius") && c.flowfield.type != FlowfieldType::Analytic)
    return "applies only to flowfield type analytic";
  if (b == "flowfield.freestream" && c.flowfield.type != FlowfieldType::Mesh)
    return "applies only to flowfield type mesh";
  if ((b == "atmosphere.temperature" || b == "atmosphere.pressure_altitude") && c.density)
    return "atmosphere.density is given and overrides it";
  if (b == "aero.side_force_coefficient" && c.model != Model::Dof4) return "applies only to model 4dof";
  if (b == "aero.drag_coefficient" && c.aero.model != AeroModel::SphereDrag)
    return "applies only to aero.model sphere_drag";
  if (b == "aero.damping" && p.rank == 0 && c.aero.damping_per_axis)
    return "the case gives damping per axis: vary aero.damping[0], [1] or [2]";
  if (b == "aero.damping" && p.rank == 1 && !c.aero.damping_per_axis)
    return "the case gives one damping for all axes: vary aero.damping";
  if ((b == "release.orientation" || (b == "release.angular_velocity" && p.rank == 0)) && six)
    return "is a 3dof/4dof key; with model 6dof vary release.euler[i] or release.angular_velocity[i]";
  if ((b == "release.euler" || b == "release.orientation.euler" || b == "release.quaternion" ||
       b == "release.orientation.quaternion" || b == "release.body_rates" ||
       (b == "release.angular_velocity" && p.rank == 1)) &&
      !six)
    return "applies only to model 6dof (the case says " + model + ")";
  if ((b == "release.euler" || b == "release.orientation.euler") && six && !c.release.euler)
    return "the case gives release.orientation as a quaternion";
  if ((b == "release.quaternion" || b == "release.orientation.quaternion") && six)
    return "quaternion components cannot be varied one by one (it must stay a unit quaternion); give "
           "release.orientation as {euler: [...]} and vary release.euler[i]";
  if (starts("stop.plane.") && !c.stop.plane) return "the case has no stop.plane";
  return {};
}

/// The registry entry of monte_carlo.vary's key `key`, once this case can vary it: a numeric key
/// that applies to the case and is not set once per campaign.
const KeyDef& varyKey(const Ctx& ctx, const Case& c, const std::string& key, const Val& dv) {
  ParsedPath pp;
  const KeyDef* def = findKey(key, pp);
  if (!def)
    fail(ctx, dv.path, dv.key_line,
         "\"" + key + "\" is not a numeric key of the case (e.g. fragment.length, release.position[1], aero.damping)");
  const std::string problem = varyProblem(c, *def, pp);
  if (!problem.empty()) fail(ctx, dv.path, dv.key_line, "cannot vary \"" + key + "\": " + problem);
  // The integrator, the flowfield and the stop plane are built once per campaign: these keys are
  // the same for every sample, so varying them would be recorded but have no effect.
  for (const char* fixed :
       {"integration.", "stop.", "gravity", "flowfield.", "aero.side_force_coefficient", "aero.drag_coefficient"})
    if (key.rfind(fixed, 0) == 0)
      fail(ctx, dv.path, dv.key_line,
           "cannot vary \"" + key + "\": it is set once per campaign (integrator, flowfield and stop plane are "
           "shared by all samples); run one case per value instead");
  return *def;
}

/// What a distribution's numbers are: a value of the varied key (checked against its range), a
/// spread (a temperature's sd is a difference: no offset) or a plain number (lognormal's mu, sigma).
enum class ParamRole : unsigned char { Value, Spread, Plain };

struct DistForm {
  std::vector<ParamRole> roles;  // empty for choice: any number of values
  std::string text;              // "[lo, hi]", for messages
};

DistForm distForm(DistKind k) {
  using R = ParamRole;
  switch (k) {
    case DistKind::Uniform: return {{R::Value, R::Value}, "[lo, hi]"};
    case DistKind::Normal: return {{R::Value, R::Spread}, "[mean, sd]"};
    case DistKind::TruncatedNormal: return {{R::Value, R::Spread, R::Value, R::Value}, "[mean, sd, lo, hi]"};
    case DistKind::Lognormal: return {{R::Plain, R::Plain}, "[mu, sigma] (of ln x, x in SI)"};
    case DistKind::Choice: break;
  }
  return {{}, "[a, b, ...]"};
}

/// A lognormal parameter: a number without a unit (mu and sigma are of ln x, x in SI).
double readPlainNumber(const Ctx& ctx, const Val& ev) {
  const std::string& t = scalar(ctx, ev, "a plain number");
  Quantity q;
  try {
    q = parseQuantity(t);
  } catch (const InputError&) {
    fail(ctx, ev.path, ev.line, "expected a plain number, got " + describe(ev.node));
  }
  if (q.has_unit)
    fail(ctx, ev.path, ev.line,
         "lognormal parameters are plain numbers (mu and sigma of ln x, x in SI), got " + describe(ev.node));
  return q.value_si;
}

/// The numbers of a distribution, in SI, each read as its role says. A normal distribution's
/// values, and a truncated normal's mean, may lie outside the key's range (only its bounds count).
std::vector<double> readDistParams(const Ctx& ctx, const Val& pv, DistKind kind, const KeyDef& def) {
  DistForm form = distForm(kind);
  if (!pv.node.IsSequence()) fail(ctx, pv.path, pv.line, "expected " + form.text + ", got " + describe(pv.node));
  const std::size_t n = pv.node.size();
  if (kind == DistKind::Choice) {
    if (n == 0) fail(ctx, pv.path, pv.line, "expected at least one value " + form.text);
    form.roles.assign(n, ParamRole::Value);
  } else if (n != form.roles.size()) {
    fail(ctx, pv.path, pv.line,
         "expected " + form.text + " (" + std::to_string(form.roles.size()) + " values), got " + std::to_string(n));
  }
  std::vector<double> params;
  for (std::size_t i = 0; i < n; ++i) {
    const Val ev = element(pv, i);
    if (form.roles[i] == ParamRole::Plain) {
      params.push_back(readPlainNumber(ctx, ev));
      continue;
    }
    const double x = readQuantity(ctx, ev, def.dim, form.roles[i] == ParamRole::Spread);
    const bool unbounded = kind == DistKind::Normal || (kind == DistKind::TruncatedNormal && i == 0);
    if (form.roles[i] == ParamRole::Value && !unbounded) checkRange(ctx, ev, x, def.range);
    params.push_back(x);
  }
  return params;
}

/// The distribution's own rules: lo <= hi, sd and sigma >= 0 (each refused at its number's line).
void checkDistParams(const Ctx& ctx, const Val& pv, const Distribution& d) {
  const std::vector<double>& pr = d.params;
  const auto bad = [&](std::size_t i, const std::string& what) {
    const Val ev = element(pv, i);
    fail(ctx, ev.path, ev.line, what);
  };
  switch (d.kind) {
    case DistKind::Uniform:
      if (pr[0] > pr[1]) bad(0, "uniform: lo must not exceed hi");
      break;
    case DistKind::Normal:
      if (pr[1] < 0) bad(1, "normal: sd must be >= 0");
      break;
    case DistKind::TruncatedNormal:
      if (pr[1] < 0) bad(1, "truncated_normal: sd must be >= 0");
      if (pr[2] > pr[3]) bad(2, "truncated_normal: lo must not exceed hi");
      break;
    case DistKind::Lognormal:
      if (pr[1] < 0) bad(1, "lognormal: sigma must be >= 0");
      break;
    case DistKind::Choice: break;
  }
}

/// One `key: {distribution: [numbers]}` entry of monte_carlo.vary.
Distribution readDistribution(const Ctx& ctx, const Val& dv, const KeyDef& def) {
  const std::string dist_forms =
      "{uniform: [lo, hi]}, {normal: [mean, sd]}, {truncated_normal: [mean, sd, lo, hi]}, {lognormal: [mu, "
      "sigma]} or {choice: [a, b, ...]}";
  if (!dv.node.IsMap()) fail(ctx, dv.path, dv.line, "expected one distribution: " + dist_forms + ", got " + describe(dv.node));
  const MapView dm(ctx, dv);
  if (dm.entries().size() != 1)
    fail(ctx, dv.path, dv.line, "expected one distribution: " + dist_forms + ", got " + std::to_string(dm.entries().size()));
  const auto& [dname, pv] = dm.entries().front();
  const DistKind* kind = findChoice(kDistributions, dname);
  if (!kind)
    fail(ctx, pv.path, pv.key_line,
         "unknown distribution \"" + dname + "\" (valid: " + join(namesOf(kDistributions)) + ")");
  Distribution d;
  d.kind = *kind;
  d.params = readDistParams(ctx, pv, d.kind, def);
  checkDistParams(ctx, pv, d);
  return d;
}

void parseVary(const Ctx& ctx, const Val& v, const Case& c, MonteCarloSpec& mc) {
  const MapView m(ctx, v);
  // On a copy: numericKey(Case&) sets an optional value the case leaves out (fragment.mass, ...),
  // which the resolved case must not show.
  Case probe = c;
  std::vector<const double*> seen;  // the value each entry of mc.vary varies
  for (const auto& [key, dv] : m.entries()) {
    const KeyDef& def = varyKey(ctx, c, key, dv);
    const double* target = numericKey(probe, key);
    if (!target) fail(ctx, dv.path, dv.key_line, "cannot vary \"" + key + "\" in this case");
    for (std::size_t i = 0; i < seen.size(); ++i)
      if (seen[i] == target)
        fail(ctx, dv.path, dv.key_line,
             "varies the same value as \"" + mc.vary[i].key + "\" (line " + std::to_string(mc.vary[i].loc.line) + ")");
    seen.push_back(target);
    mc.vary.push_back(VarySpec{key, readDistribution(ctx, dv, def), sourceOf(ctx, dv.path, dv.key_line)});
  }
}

/// A targets[].name, read at v: an error naming the line and the case's targets otherwise
/// (the targets are parsed before monte_carlo).
std::string readTargetName(const Ctx& ctx, const Val& v, const Case& c) {
  const std::string name = readString(ctx, v, "a target name");
  std::vector<std::string_view> names;
  for (const TargetSpec& t : c.targets) names.push_back(t.name);
  if (std::find(names.begin(), names.end(), name) == names.end())
    fail(ctx, v.path, v.line,
         "no target is named \"" + name + "\"" +
             (names.empty() ? std::string(" (the case has no targets)") : " (targets: " + join(names) + ")"));
  return name;
}

/// monte_carlo.stop_when.criterion: one of the stop target's criteria (by name).
std::string readStopCriterion(const Ctx& ctx, const Val& v, const Case& c, const std::string& target) {
  const std::string name = readString(ctx, v, "a criterion name");
  const auto t = std::find_if(c.targets.begin(), c.targets.end(), [&](const TargetSpec& x) { return x.name == target; });
  std::vector<std::string_view> names;
  for (const CriterionSpec& cs : t->criteria) names.push_back(cs.name);
  if (std::find(names.begin(), names.end(), name) == names.end())
    fail(ctx, v.path, v.line,
         "target \"" + target + "\" has no criterion named \"" + name + "\"" +
             (names.empty() ? std::string(" (it has no criteria)") : " (its criteria: " + join(names) + ")"));
  return name;
}

/// monte_carlo.subset (method subset_simulation): the event's target (and criterion) and the
/// algorithm's sizes.
SubsetSpec parseSubset(const Ctx& ctx, const Val& v, const Case& c) {
  const MapView d(ctx, v);
  d.allowOnly({"p0", "samples_per_level", "max_levels", "target", "criterion"});
  SubsetSpec s;
  s.loc = SourceLoc{ctx.file, v.key_line, 0};
  const Val& tv = d.require("target", "the name of the target whose hit is the rare event");
  s.target = readTargetName(ctx, tv, c);
  s.target_loc = sourceOf(ctx, tv.path, tv.line);
  if (const Val* q = d.find("criterion")) {
    s.criterion = readString(ctx, *q, "a criterion name of the target");
    s.criterion_loc = sourceOf(ctx, q->path, q->line);
  }
  if (const Val* q = d.find("p0")) {
    s.p0 = readQuantity(ctx, *q, kNone);
    const double levels = 1 / s.p0;
    if (!(s.p0 > 0 && s.p0 <= 0.5) || std::abs(levels - std::round(levels)) > 1e-9)
      fail(ctx, q->path, q->line, "must be in (0, 0.5] with 1/p0 a whole number (0.1, 0.2, 0.25, 0.5), got " + describe(q->node));
  }
  if (const Val* q = d.find("samples_per_level")) s.samples_per_level = readInt(ctx, *q, 2, std::int64_t{1} << 40);
  const double seeds = double(s.samples_per_level) * s.p0;
  if (std::abs(seeds - std::round(seeds)) > 1e-9 || seeds < 1) {
    const Val* q = d.find("samples_per_level");
    fail(ctx, q ? q->path : tv.path, q ? q->line : tv.line,
         "samples_per_level times p0 must be a whole number >= 1, got " + std::to_string(s.samples_per_level) + " x " +
             fmtNum(s.p0));
  }
  if (const Val* q = d.find("max_levels")) s.max_levels = static_cast<int>(readInt(ctx, *q, 1, 100));
  return s;
}

/// monte_carlo.method, .sensitivity and .subset, and the combinations they refuse.
void parseAnalysisKeys(const Ctx& ctx, const MapView& m, const Case& c, MonteCarloSpec& mc) {
  if (const Val* p = m.find("method")) {
    const std::string s = scalar(ctx, *p, "a method (monte_carlo | subset_simulation)");
    if (s != "monte_carlo" && s != "subset_simulation")
      fail(ctx, p->path, p->line, "unknown method \"" + s + "\" (valid: monte_carlo, subset_simulation)");
    mc.method = s;
    mc.method_loc = sourceOf(ctx, p->path, p->line);
  }
  if (const Val* p = m.find("sensitivity")) {
    const std::string s = scalar(ctx, *p, "a sensitivity analysis (sobol)");
    if (s != "sobol") fail(ctx, p->path, p->line, "unknown sensitivity \"" + s + "\" (valid: sobol)");
    mc.sensitivity = s;
    mc.sensitivity_loc = sourceOf(ctx, p->path, p->line);
    if (mc.stop_when)
      fail(ctx, p->path, p->line, "cannot be used with monte_carlo.stop_when (line " + std::to_string(mc.stop_when->loc.line) +
                                      "): the design needs all its rows");
  }
  const Val* sub = m.find("subset");
  if (sub) mc.subset = parseSubset(ctx, *sub, c);
  if (mc.method == "subset_simulation") {
    const Val* p = m.find("method");
    if (!sub) fail(ctx, p->path, p->line, "subset_simulation needs monte_carlo.subset with a target (and optionally a criterion)");
    if (!mc.sensitivity.empty())
      fail(ctx, p->path, p->line, "subset_simulation cannot be used with monte_carlo.sensitivity (line " +
                                      std::to_string(mc.sensitivity_loc.line) + ")");
    if (mc.stop_when)
      fail(ctx, p->path, p->line, "subset_simulation cannot be used with monte_carlo.stop_when (line " +
                                      std::to_string(mc.stop_when->loc.line) + "): it stops when its last level is reached");
  } else if (sub) {
    fail(ctx, sub->path, sub->key_line, "needs monte_carlo.method: subset_simulation");
  }
}

void parseMonteCarlo(const Ctx& ctx, const Val& v, Case& c) {
  const MapView m(ctx, v);
  m.allowOnly({"samples", "seed", "sampling", "vary", "damping_scaling", "stop_when", "method", "sensitivity", "subset"});
  MonteCarloSpec mc;
  if (const Val* p = m.find("samples")) mc.samples = readInt(ctx, *p, 1, std::int64_t{1} << 50);
  if (const Val* p = m.find("seed")) mc.seed = readUInt64(ctx, *p);
  if (const Val* p = m.find("sampling")) {
    const std::string s = scalar(ctx, *p, "a sampling method (random | lhs | sobol)");
    if (s != "random" && s != "lhs" && s != "sobol")
      fail(ctx, p->path, p->line, "unknown sampling \"" + s + "\" (valid: random, lhs, sobol)");
    mc.sampling = s;
  }
  if (const Val* p = m.find("damping_scaling")) {
    const MapView d(ctx, *p);
    d.allowOnly({"reference_length", "exponent"});
    if (!shapeTakes(c.fragment.shape, "length"))
      fail(ctx, p->path, p->key_line,
           "needs fragment.length, which shape " + std::string(toString(c.fragment.shape)) + " does not have");
    DampingScaling ds;
    ds.reference_length = readQuantity(ctx, d.require("reference_length", "L0 of thesis eq 6.1"), kLength, Range::Positive);
    if (const Val* q = d.find("exponent")) ds.exponent = readQuantity(ctx, *q, kNone);
    mc.damping_scaling = ds;
  }
  if (const Val* p = m.find("vary")) parseVary(ctx, *p, c, mc);
  if (const Val* p = m.find("stop_when")) {
    // Adaptive stopping (the targets are parsed before monte_carlo, so the name can be checked).
    const MapView d(ctx, *p);
    d.allowOnly({"target", "criterion", "ci_halfwidth", "min_samples"});
    StopWhenSpec sw;
    sw.loc = SourceLoc{ctx.file, p->key_line, 0};
    const Val& tv = d.require("target", "the name of one of targets");
    sw.target = readTargetName(ctx, tv, c);
    if (const Val* q = d.find("criterion")) sw.criterion = readStopCriterion(ctx, *q, c, sw.target);
    const Val& hv = d.require("ci_halfwidth", "half-width of the 95% interval of the hit probability, e.g. 0.005");
    sw.ci_halfwidth = readQuantity(ctx, hv, kNone);
    if (!(sw.ci_halfwidth > 0 && sw.ci_halfwidth <= 0.5))
      fail(ctx, hv.path, hv.line, "must be a probability in (0, 0.5], got " + describe(hv.node));
    if (const Val* q = d.find("min_samples")) sw.min_samples = readInt(ctx, *q, 0, std::int64_t{1} << 50);
    mc.stop_when = sw;
  }
  parseAnalysisKeys(ctx, m, c, mc);
  c.monte_carlo = std::move(mc);
}

void parseOutput(const Ctx& ctx, const Val& v, Case& c) {
  const MapView m(ctx, v);
  m.allowOnly({"dir", "trajectories", "footprint_bins", "plots"});
  OutputSpec& o = c.output;
  if (const Val* p = m.find("dir")) o.dir = readString(ctx, *p, "a folder");
  if (const Val* p = m.find("trajectories"))
    o.trajectories = static_cast<int>(readInt(ctx, *p, 0, std::numeric_limits<int>::max()));
  if (const Val* p = m.find("footprint_bins")) {
    o.footprint_bins.clear();
    if (p->node.IsSequence()) {
      if (p->node.size() < 1 || p->node.size() > 2)
        fail(ctx, p->path, p->line, "expected one bin size or two [a, b], got " + std::to_string(p->node.size()));
      for (std::size_t i = 0; i < p->node.size(); ++i)
        o.footprint_bins.push_back(readQuantity(ctx, element(*p, i), kLength, Range::Positive));
    } else {
      o.footprint_bins.push_back(readQuantity(ctx, *p, kLength, Range::Positive));
    }
  }
  if (const Val* p = m.find("plots")) o.plots = readBool(ctx, *p);
}

}  // namespace

/// The line (1-based) of the --- marker that starts a second non-empty YAML document in text, or
/// 0. A marker (---, or ... ending a document) is one at the start of a line followed by a blank
/// or the line's end: YAML forbids either there inside a scalar. The first document may begin
/// with a marker (after %directives); a later document (after ---, or content after a ...) is
/// empty when it holds only blank lines, comments and ~; content after a ... is reported at its
/// own line.
int detail::secondDocumentLine(const std::string& text) {
  auto marker = [](std::string_view l, std::string_view m) {
    return l.substr(0, 3) == m && (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
  };
  auto empty = [](std::string_view l) {  // blank, a comment, or ~ (null)
    const std::size_t b = l.find_first_not_of(" \t\r");
    if (b == std::string_view::npos || l[b] == '#') return true;
    const std::size_t e = l.find_last_not_of(" \t\r");
    return l.substr(b, e - b + 1) == "~";
  };
  bool content = false;  // the first document has begun (content, or a --- marker)
  int second = 0;        // the line of the marker after it, while its document is still empty
  int ended = 0;         // the line of a ... that ended the first document
  int line = 0;
  for (std::size_t pos = 0; pos <= text.size(); ++line) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    std::string_view l(text.data() + pos, nl - pos);
    pos = nl + 1;
    if (line == 0 && l.substr(0, 3) == "\xEF\xBB\xBF") l.remove_prefix(3);  // a byte-order mark
    if (marker(l, "---")) {
      if (content && second == 0) second = line + 1;
      content = true;
      l.remove_prefix(3);  // (content may follow on the marker's line)
    } else if (marker(l, "...")) {
      if (content && second == 0) ended = line + 1;  // content after it is a document of its own
      continue;
    } else if (!content && !l.empty() && l[0] == '%') {
      continue;  // a directive
    }
    if (empty(l)) continue;
    if (second > 0) return second;
    if (ended > 0) return line + 1;
    content = true;
  }
  return 0;
}

namespace {

/// The YAML document of a case file's text: one document, a mapping at the top.
YAML::Node loadYaml(const Ctx& ctx, const std::string& text) {
  // One case per file: a second document (after a --- line) would be dropped unseen by Load,
  // which reads the first (two cases pasted into one file, a stray --- inside one). Found by
  // scanning the lines, not with YAML::LoadAll, which loops forever on some malformed files
  // (yaml-cpp 0.7; found by fuzz_case).
  if (const int second = detail::secondDocumentLine(text); second > 0)
    fail(ctx, "", second, "a second YAML document begins here: a case file holds one case; remove the --- line or split the file");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError("invalid YAML: " + e.msg + " (" + SourceLoc{ctx.file, e.mark.line >= 0 ? e.mark.line + 1 : 0, 0}.str() +
                     ")");
  }
  if (!root || root.IsNull()) fail(ctx, "", 0, "the case file is empty");
  if (!root.IsMap())
    fail(ctx, "", lineOf(root, 1),
         "expected a mapping of keys (model: ..., flowfield: ...) at the top level, got " + describe(root));
  return root;
}

/// schema, name, units and model: the keys that say how to read the sections.
void parseHeader(Ctx& ctx, const MapView& top, Case& c) {
  if (const Val* p = top.find("schema")) {
    const std::int64_t s = readInt(ctx, *p, 0, std::numeric_limits<int>::max());
    if (s != 1) fail(ctx, p->path, p->line, "unsupported schema " + std::to_string(s) + " (this version reads schema 1)");
    c.schema = static_cast<int>(s);
  }
  if (const Val* p = top.find("name")) c.name = scalar(ctx, *p, "a string");
  if (const Val* p = top.find("units")) ctx.units = readChoice(ctx, *p, kUnitSystems, "unit system");
  c.units_us = ctx.units == UnitSystem::US;
  c.model = readChoice(ctx, top.require("model", "3dof | 4dof | 6dof"), kModels, "model");
  ctx.model = c.model;
}

/// The sections, in the order their checks need: the model before all, the flowfield type before
/// the vary keys, stop.plane before the targets, the targets before monte_carlo.stop_when.
void parseSections(Ctx& ctx, const MapView& top, Case& c) {
  const auto section = [&](std::string_view key) {
    return top.has(key) ? *top.find(key) : absent(std::string(key), top.line());
  };
  parseAtmosphere(ctx, section("atmosphere"), c);
  if (!top.has("flowfield"))
    fail(ctx, "flowfield.type", top.line(), "required key is missing (uniform | mesh | analytic)");
  parseFlowfield(ctx, section("flowfield"), c);
  if (const Val* p = top.find("gravity")) c.gravity = readVec3(ctx, *p, kAcceleration), inPlaneFor3Dof(ctx, *p, c, c.gravity);
  parseFragment(ctx, section("fragment"), c);
  if (!top.has("aero"))
    fail(ctx, "aero.model", top.line(),
         "required key is missing (flat_plate_empirical | table | table6 | flat_plate_6dof | sphere_drag | none)");
  parseAero(ctx, section("aero"), c);
  parseRelease(ctx, section("release"), c);
  parseIntegration(ctx, section("integration"), c);
  parseStop(ctx, section("stop"), c);
  parseTargets(ctx, section("targets"), c);
  if (const Val* p = top.find("monte_carlo")) parseMonteCarlo(ctx, *p, c);
  parseOutput(ctx, section("output"), c);
}

/// Every file the case names (flowfield.file, aero.table, ...) exists, or an error at its key.
void checkNamedFiles(const Ctx& ctx) {
  for (const FileRef& f : ctx.files) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(f.path, ec)) fail(ctx, f.key, f.line, "file not found: \"" + f.path + "\"");
  }
}

/// Where a case's text comes from: its name in messages, the folder its relative paths start from,
/// whether the files it names must exist, and the keys set from outside it.
struct Source {
  const std::string& name;
  std::filesystem::path dir;
  bool check_files;
  const std::vector<CaseOverride>& overrides;
};

Case parseImpl(const std::string& text, const Source& src) {
  Ctx ctx;
  ctx.file = src.name;
  ctx.dir = src.dir;
  YAML::Node root = loadYaml(ctx, text);
  ctx.overrides = detail::applyOverrides(root, src.overrides, src.name);
  const int top_line = lineOf(root, 1);
  const MapView top(ctx, Val{root, "", top_line, top_line});
  top.allowOnly({"schema", "name", "units", "model", "atmosphere", "flowfield", "gravity", "fragment", "aero",
                 "release", "integration", "stop", "targets", "monte_carlo", "output"});
  Case c;
  c.loc = SourceLoc{src.name, 0, 0};
  parseHeader(ctx, top, c);
  parseSections(ctx, top, c);
  if (src.check_files) checkNamedFiles(ctx);
  return c;
}

}  // namespace

std::string_view toString(FlowfieldType t) { return nameOf(kFlowfieldTypes, t); }
std::string_view toString(AnalyticKind k) { return nameOf(kAnalyticKinds, k); }
std::string_view toString(FieldLocation l) { return nameOf(kFieldLocations, l); }
std::string_view toString(TargetShape s) { return nameOf(kTargetShapes, s); }
std::string_view toString(DistKind k) { return nameOf(kDistributions, k); }

Case loadCase(const std::string& path) {
  static const std::vector<CaseOverride> kNone;
  return loadCase(path, kNone);
}

Case loadCase(const std::string& path, const std::vector<CaseOverride>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError("\"" + path + "\" is a folder, not a case file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open case file \"" + path + "\"");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError("cannot read case file \"" + path + "\"");
  return parseImpl(ss.str(), Source{path, std::filesystem::path(path).parent_path(), true, overrides});
}

Case parseCase(const std::string& yaml_text, const std::string& filename) {
  static const std::vector<CaseOverride> kNone;
  return parseImpl(yaml_text, Source{filename, std::filesystem::path(filename).parent_path(), false, kNone});
}

Case parseCaseText(const std::string& yaml, const std::string& name, const std::string& base_dir,
                   const std::vector<CaseOverride>& overrides) {
  return parseImpl(yaml, Source{name, base_dir, true, overrides});
}

}  // namespace icetraj::io

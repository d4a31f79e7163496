#include "io/flowfield_cache.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "kernel/error.hpp"

namespace icetraj::io {
namespace {

namespace fs = std::filesystem;

std::string num(double x) {
  std::ostringstream os;
  os.precision(12);
  os << x;
  return os.str();
}

/// The "recipe" value of a .json written by flowgen::generateFlowfield(), or "".
std::string recordedKey(const std::string& json_path) {
  std::ifstream in(json_path);
  if (!in) return {};
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string t = ss.str();
  const std::string tag = "\"recipe\": \"";
  const auto b = t.find(tag);
  if (b == std::string::npos) return {};
  const auto e = t.find('"', b + tag.size());
  return e == std::string::npos ? std::string() : t.substr(b + tag.size(), e - b - tag.size());
}

std::string quoted(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

}  // namespace

std::string flowfieldRecipeKey(const FlowGenerateSpec& s) {
  std::string k = "geometry=" + s.geometry + ";section=" + s.section + ";ice=" + s.ice + ";mesh=" + s.mesh +
                  ";speed=" + num(s.speed) + ";mach=" + num(s.mach) + ";lift=" + (s.lift ? "1" : "0");
  if (s.geometry == "airfoil") k += ";aoa_deg=" + num(s.aoa * 180 / std::numbers::pi) + ";chord=" + num(s.chord);
  return k;
}

double flowfieldExpectedSeconds(const FlowGenerateSpec& s) {
  const bool prod = s.mesh == "production";
  if (s.geometry == "airfoil") return prod ? 20 : 3;
  return prod ? 300 : 15;
}

std::string flowfieldGenerationReason(const Case& c) {
  if (c.flowfield.type != FlowfieldType::Mesh || !c.flowfield.mesh.generate.enabled) return {};
  const std::string& file = c.flowfield.mesh.file;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return "not found: generating it on first use";
  const std::string rec = recordedKey(file + ".json");
  if (rec == flowfieldRecipeKey(c.flowfield.mesh.generate)) return {};
  return rec.empty() ? "has no " + file + ".json record: regenerating"
                     : "was made from other flowfield.generate parameters: regenerating";
}

void runFlowfieldGenerator(const std::string& case_file) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  fs::path gen;
  if (!ec)
    for (const fs::path& cand : {exe.parent_path() / "icetraj-flowgen", exe.parent_path() / "../tools/icetraj-flowgen"})
      if (fs::exists(cand, ec)) {
        gen = cand;
        break;
      }
  if (gen.empty())
    throw InputError(case_file +
                     ": flowfield.generate: the flowfield must be made, but icetraj-flowgen was not found next to this "
                     "program (build with -DICETRAJ_ENABLE_FLOWGEN=ON: libgmsh-dev, libsuitesparse-dev)");
  const std::string cmd = quoted(gen.string()) + " " + quoted(case_file) + " 1>&2";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    throw InputError(case_file + ": flowfield.generate: icetraj-flowgen failed (" +
                     (code >= 0 ? "exit status " + std::to_string(code) : std::string("killed by a signal")) +
                     "); its message is above");
  }
}

}  // namespace icetraj::io

// Case overrides: each one's key path walked through the case file's YAML (creating the mappings it
// needs) and its value, parsed as YAML text, put there before the parser's checks run.
#include "io/case/detail/case_overrides.hpp"

#include <charconv>
#include <cstddef>
#include <optional>

#include "kernel/error.hpp"

namespace icetraj::io::detail {

namespace {

/// One step of a key path: a mapping's key, or an index into a list.
struct Step {
  std::string key;                   // empty for an index
  std::optional<std::size_t> index;  // [i]
};

[[noreturn]] void overrideFail(const std::string& path, const std::string& what, const std::string& label) {
  throw InputError((path.empty() ? std::string() : path + ": ") + what + " (" + label + ")");
}

constexpr const char* kPathForm = "a key path is key names joined by dots, with [i] after a list "
                                  "(fragment.thickness, release.position[1], targets[0].circle.diameter)";

/// The [i] indices at k[i...]; i is left after them.
void readIndices(const std::string& k, std::size_t& i, std::vector<Step>& steps, const std::string& label) {
  while (i < k.size() && k[i] == '[') {
    const std::size_t close = k.find(']', i);
    std::size_t n = 0;
    const char* first = k.data() + i + 1;
    const char* last = close == std::string::npos ? first : k.data() + close;
    const auto r = std::from_chars(first, last, n);
    if (close == std::string::npos || close == i + 1 || r.ec != std::errc() || r.ptr != last)
      overrideFail(k, "expected an index [0], [1], ... at character " + std::to_string(i + 1) + "; " + kPathForm, label);
    steps.push_back({{}, n});
    i = close + 1;
  }
}

/// "targets[0].circle.diameter" as its steps: targets, [0], circle, diameter.
std::vector<Step> keySteps(const std::string& k, const std::string& label) {
  std::vector<Step> steps;
  std::size_t i = 0;
  while (true) {
    const std::size_t end = std::min(k.find_first_of(".[]", i), k.size());
    if (end == i) overrideFail(k, k.empty() ? "the key path is empty" : kPathForm, label);
    steps.push_back({k.substr(i, end - i), std::nullopt});
    i = end;
    readIndices(k, i, steps, label);
    if (i == k.size()) return steps;
    if (k[i] != '.') overrideFail(k, kPathForm, label);
    ++i;
  }
}

/// The override's value text as a YAML node (empty text is null), read as the value of a key in a
/// case file: indented under "v:". (Read alone, yaml-cpp takes the first node of the text and
/// drops what follows it: "[1, 2, 0] ft" would be [1, 2, 0] in the unit system's unit.)
YAML::Node valueNode(const CaseOverride& o, const std::string& label) {
  if (const int second = secondDocumentLine(o.value); second > 0)
    overrideFail(o.key, "the value holds a second YAML document (a --- at its line " + std::to_string(second) + ")",
                 label);
  std::string text = "v:\n  ";
  for (const char ch : o.value) text += ch == '\n' ? std::string("\n  ") : std::string(1, ch);
  try {
    const YAML::Node wrapped = YAML::Load(text);
    return wrapped["v"];
  } catch (const YAML::Exception& e) {
    overrideFail(o.key, "invalid YAML in the value: " + e.msg, label);
  }
}

std::string kindOf(const YAML::Node& n) {
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  if (n.IsScalar()) return "\"" + n.Scalar() + "\"";
  return "nothing";
}

/// Sets one override into root; returns what it owns.
std::string applyOne(YAML::Node& root, const CaseOverride& o, const std::string& label) {
  const std::vector<Step> steps = keySteps(o.key, label);
  const YAML::Node value = valueNode(o, label);
  YAML::Node cur = root;  // a handle; reset() moves it without assigning through it (yaml-cpp's = would)
  std::string path, owned;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const Step& st = steps[s];
    const bool last = s + 1 == steps.size();
    const std::string here = st.index ? path + "[" + std::to_string(*st.index) + "]" : (path.empty() ? st.key : path + "." + st.key);
    if (st.index) {
      if (!cur.IsSequence()) overrideFail(o.key, path + " is " + kindOf(cur) + ", not a list", label);
      if (*st.index >= cur.size())
        overrideFail(o.key, path + " has " + std::to_string(cur.size()) + " values: there is no [" + std::to_string(*st.index) + "]",
                     label);
      if (last) {
        cur[*st.index] = value;
      } else {
        YAML::Node next = cur[*st.index];
        cur.reset(next);
      }
    } else {
      if (cur.IsDefined() && !cur.IsNull() && !cur.IsMap())
        overrideFail(o.key, path + " is " + kindOf(cur) + ", not a mapping (key: value)", label);
      const bool exists = static_cast<const YAML::Node&>(cur)[st.key].IsDefined();  // const: adds no key
      if (!exists && owned.empty()) owned = here;
      if (last) {
        cur[st.key] = value;
      } else {
        if (!exists) cur[st.key] = YAML::Node(YAML::NodeType::Map);
        YAML::Node next = cur[st.key];
        cur.reset(next);
      }
    }
    path = here;
  }
  return owned.empty() ? path : owned;
}

/// Whether `path` is `owned` or lies under it (owned.x, owned[i]).
bool holds(std::string_view owned, std::string_view path) {
  if (!path.starts_with(owned)) return false;
  return path.size() == owned.size() || path[owned.size()] == '.' || path[owned.size()] == '[';
}

}  // namespace

std::vector<OverrideSite> applyOverrides(YAML::Node& root, const std::vector<CaseOverride>& overrides,
                                         const std::string& case_name) {
  std::vector<OverrideSite> sites;
  for (const CaseOverride& o : overrides) {
    const std::string label = "override " + o.key + " = \"" + o.value + "\" on " + (case_name.empty() ? "<case>" : case_name);
    sites.push_back({applyOne(root, o, label), label});
  }
  return sites;
}

const OverrideSite* overrideAt(const std::vector<OverrideSite>& sites, std::string_view path) {
  const OverrideSite* best = nullptr;
  for (const OverrideSite& s : sites)
    if (holds(s.owned, path) && (!best || s.owned.size() >= best->owned.size())) best = &s;
  return best;
}

}  // namespace icetraj::io::detail

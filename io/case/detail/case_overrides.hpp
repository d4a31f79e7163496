#pragma once
// Case overrides (io/case/case_file.hpp's CaseOverride) applied to a case file's YAML before the
// parser checks it, so that an override meets the same checks and messages as the file's own
// keys; messages about what an override set name the override instead of a line of the file.
#include <yaml-cpp/yaml.h>

#include <string>
#include <string_view>
#include <vector>

#include "io/case/case_file.hpp"

namespace icetraj::io::detail {

/// The part of the case that one override set: the shallowest key path it created or replaced
/// (a key it added under a section the file lacks owns the section), and what messages call it.
struct OverrideSite {
  std::string owned;  // "fragment.thickness", "atmosphere", "release.position[1]"
  std::string label;  // override fragment.thickness = "0.3 in" on cases/x.yaml
};

/**
 * Sets each override's key in `root` (the case's top-level mapping), in order (a later one wins),
 * creating the mappings its path needs. Throws InputError naming the override for a malformed key
 * path, a value that is not YAML, or a path through a value that is not a mapping or list
 * (or an index past a list's end). `case_name` is the case file's name, for the labels.
 */
std::vector<OverrideSite> applyOverrides(YAML::Node& root, const std::vector<CaseOverride>& overrides,
                                         const std::string& case_name);

/// The override whose site holds `path` (the longest owned prefix of it), or nullptr.
const OverrideSite* overrideAt(const std::vector<OverrideSite>& sites, std::string_view path);

/// The line (1-based) of the --- marker that starts a second non-empty YAML document in text, or
/// 0 (case_file.cpp).
int secondDocumentLine(const std::string& text);

}  // namespace icetraj::io::detail

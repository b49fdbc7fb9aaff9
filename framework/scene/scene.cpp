// Transfer modes and the small Scene queries; parsing is in scene_json.cpp, building the mesh
// and the envmap in scene_build.cpp.
#include "scene/scene.h"

#include <algorithm>

namespace prt {

const char* to_string(TransferMode m) {
  switch (m) {
    case TransferMode::Unshadowed:
      return "unshadowed";
    case TransferMode::Shadowed:
      return "shadowed";
    case TransferMode::Interreflected:
      return "interreflected";
  }
  return "?";
}

bool mode_needs_visibility(TransferMode m) { return m != TransferMode::Unshadowed; }

const std::vector<std::string>& transfer_mode_names() {
  static const std::vector<std::string> names = {"unshadowed", "shadowed", "interreflected"};
  return names;
}

bool parse_transfer_mode(const std::string& name, TransferMode* out) {
  for (TransferMode m :
       {TransferMode::Unshadowed, TransferMode::Shadowed, TransferMode::Interreflected})
    if (name == to_string(m)) {
      *out = m;
      return true;
    }
  return false;
}

bool Scene::needs_visibility() const {
  return std::any_of(prt.modes.begin(), prt.modes.end(), mode_needs_visibility);
}

bool Scene::has_mode(TransferMode m) const {
  return std::find(prt.modes.begin(), prt.modes.end(), m) != prt.modes.end();
}

}  // namespace prt

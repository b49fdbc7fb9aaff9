// prtlab/mesh/mesh_warning.h — where mesh loaders send their warnings (internal to mesh/).
//
// A warning is something the user should know but that does not stop the load: a skipped
// non-triangle primitive, a file normal of zero length replaced by a computed one, an ignored
// extension. Loaders take an optional sink; without one the line goes to stderr.
#pragma once

#include <string>
#include <vector>

namespace prt {
/// Appends "<path>: <message>" to *sink, or prints "prtlab: warning: <path>: <message>" to
/// stderr when sink is null.
void emit_mesh_warning(std::vector<std::string>* sink, const std::string& path,
                       const std::string& message);
}  // namespace prt

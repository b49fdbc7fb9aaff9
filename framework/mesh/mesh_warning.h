// prtlab/mesh/mesh_warning.h — where mesh loaders send their warnings, and their shared last check
// (internal to mesh/).
//
// A warning is something the user should know but that does not stop the load: a skipped
// non-triangle primitive, a file normal of zero length replaced by a computed one, an ignored
// extension. Loaders take an optional sink; without one the line goes to stderr.
#pragma once

#include <string>
#include <vector>

namespace prt {
struct Mesh;

/// Appends "<path>: <message>" to *sink, or prints "prtlab: warning: <path>: <message>" to
/// stderr when sink is null.
void emit_mesh_warning(std::vector<std::string>* sink, const std::string& path,
                       const std::string& message);

/// Every loader's last step: validate_mesh (InputError on a bad mesh), then one warning
/// "N zero-area triangles (kept)" when there are any.
void validate_loaded_mesh(const Mesh& mesh, std::vector<std::string>* sink,
                          const std::string& path);
}  // namespace prt

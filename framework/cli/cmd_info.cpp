// Placeholder until `prtlab info` lands.
#include "cli/command.h"
namespace prt::cli {
static int run_info(const std::vector<std::string>& args) { throw UsageError{"not implemented yet"}; }
Command command_info() { return {"info", "validate and summarise a mesh, envmap or scene", "prtlab info PATH", "", run_info}; }
static int run_sh_eval(const std::vector<std::string>& args) { throw UsageError{"not implemented yet"}; }
Command command_sh_eval() { return {"sh-eval", "evaluate the SH basis at directions", "prtlab sh-eval --lmax L --dirs DIRS.npy --out Y.npy", "", run_sh_eval}; }
}  // namespace prt::cli

#include "cli/commands.h"

namespace prt::cli {

// Each command_*() is defined in its cmd_<name>.cpp.
Command command_info();
Command command_project();
Command command_precompute();
Command command_bench();
Command command_sh_eval();
Command command_rotate_light();
Command command_report();
Command command_demo();
Command command_glossy_apply();
Command command_extract_lights();
#ifdef PRTLAB_WITH_RENDER
Command command_render();
Command command_view();
#endif

const std::vector<Command>& all_commands() {
  static const std::vector<Command> table = {
      command_info(),         command_project(),        command_precompute(), command_bench(),
      command_sh_eval(),      command_rotate_light(),   command_report(),     command_demo(),
      command_glossy_apply(), command_extract_lights(),
#ifdef PRTLAB_WITH_RENDER
      command_render(),       command_view(),
#endif
  };
  return table;
}

}  // namespace prt::cli

#include "cli/commands.h"

namespace prt::cli {

// Each command_*() is defined in its cmd_<name>.cpp.
Command command_info();
Command command_sh_eval();
Command command_rotate_light();

const std::vector<Command>& all_commands() {
  static const std::vector<Command> table = {
      command_info(),
      command_sh_eval(),
      command_rotate_light(),
  };
  return table;
}

}  // namespace prt::cli

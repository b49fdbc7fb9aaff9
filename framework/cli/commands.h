// prtlab/cli/commands.h — the table of subcommands (one file each, cmd_<name>.cpp).
#pragma once

#include <vector>

#include "cli/command.h"

namespace prt::cli {
const std::vector<Command>& all_commands();
}  // namespace prt::cli

#pragma once
#include <string>
#include <vector>

namespace cleave {
// The whole `cleave` command line; returns the exit status. Sub-commands (compare, diagnose,
// calibrate) are dispatched here too.
int cli_main(const std::vector<std::string>& args);
}

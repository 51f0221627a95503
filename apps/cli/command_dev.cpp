// `aniclipart dev …`: tools for checking the model port against the reference libraries.
#include <CLI/CLI.hpp>

#include "commands.h"

namespace aniclipart::cli {

void add_dev_commands(CLI::App& app) {
  CLI::App* dev = app.add_subcommand("dev", "developer tools: model parity (forward, tokenize, keys)");
  dev->require_subcommand(1);
}

}  // namespace aniclipart::cli

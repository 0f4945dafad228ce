// Subcommands register themselves from their own file:
//   static fcv::CommandRegistrar reg_info(20, [](CLI::App& app) { auto* c = app.add_subcommand("info", "..."); ... });
// `order` sorts them in --help. A command's callback throws InputError for bad input (exit 2)
// or CheckFailed (exit 1); it may also set fcv::command_exit_code() itself.
#pragma once
#include <CLI/CLI.hpp>

#include <functional>

namespace fcv {

using CommandSetup = std::function<void(CLI::App&)>;

struct CommandRegistrar {
  CommandRegistrar(int order, CommandSetup setup);
};

// Exit status the running command wants (0 unless set).
int& command_exit_code();

// Adds the contract's --threads option to a computing command.
CLI::Option* add_threads_option(CLI::App* cmd, int& threads);

}  // namespace fcv

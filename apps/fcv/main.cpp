// The fcv command: one executable, subcommands registered by the files beside this one.
// Exit status (docs/CONTRACT.md): 0 success, 1 a check failed (error budget, regression), 2 bad
// usage or bad input, 3 an internal failure (a variant or library threw something other than
// InputError: a bug to report, not the user's input).
#include "apps/fcv/command.h"
#include "core/error.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <vector>

namespace fcv {

static std::vector<std::pair<int, CommandSetup>>& commands() {
  static std::vector<std::pair<int, CommandSetup>> c;
  return c;
}

CommandRegistrar::CommandRegistrar(int order, CommandSetup setup) { commands().emplace_back(order, std::move(setup)); }

int& command_exit_code() {
  static int code = 0;
  return code;
}

CLI::Option* add_threads_option(CLI::App* cmd, int& threads) {
  return cmd->add_option("--threads", threads, "worker threads (0 = all cores); results do not depend on it")
      ->check(CLI::NonNegativeNumber);
}

}  // namespace fcv

int main(int argc, char** argv) {
  CLI::App app{"fcv — focus+context volume visualization and RBF benchmark harness", "fcv"};
  app.set_version_flag("--version", std::string("fcv ") + FCV_VERSION);
  app.require_subcommand(1);
  auto& cmds = fcv::commands();
  std::stable_sort(cmds.begin(), cmds.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& c : cmds) c.second(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const fcv::InputError& e) {
    std::cerr << "fcv: error: " << e.what() << "\n";
    return 2;
  } catch (const fcv::CheckFailed& e) {
    std::cerr << "fcv: check failed: " << e.what() << "\n";
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {  // a file that cannot be read or written
    std::cerr << "fcv: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fcv: internal error: " << e.what() << "\n";
    return 3;
  }
  return fcv::command_exit_code();
}

#pragma once
// cairn's commands, each registered once with what it runs (as each query is one CAIRN_QUERIES
// line): the registry adds --json to every command, names an unknown command with the list of
// known ones, turns a parse error into exit 1 (and the {"error", "exit_code"} object under
// --json), and runs the one command given, whose runner's return is the exit code.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "report.h"

namespace cairn::app {

class CommandRegistry {
 public:
  using Runner = std::function<int()>;

  explicit CommandRegistry(CLI::App& app) : app_(app) {}

  /// A command of `parent` (the program when null), for its options to be added to.
  CLI::App* Add(const std::string& name, const std::string& help, CLI::App* parent = nullptr) {
    CLI::App* command = (parent ? parent : &app_)->add_subcommand(name, help);
    command->add_flag("--json", JsonOutput(), "print one JSON summary on stdout instead of text lines");
    return command;
  }
  /// A command made elsewhere (a module's own Add...Command); it gets --json here.
  CLI::App* Adopt(CLI::App* command) {
    command->add_flag("--json", JsonOutput(), "print one JSON summary on stdout instead of text lines");
    return command;
  }
  /// What `command` runs; its return is the exit code.
  void Runs(CLI::App* command, Runner run) { runners_.emplace_back(command, std::move(run)); }

  /// Parses the command line and runs the command it names.
  int Run(int argc, char** argv) {
    if (argc > 1 && argv[1][0] != '-') {
      std::string names;
      bool known = false;
      for (const auto* sub : app_.get_subcommands([](const CLI::App*) { return true; })) {
        known = known || sub->check_name(argv[1]);
        names += (names.empty() ? "" : ", ") + sub->get_name();
      }
      if (!known) return Fail("unknown command '" + std::string(argv[1]) + "'; commands: " + names, argc, argv);
    }
    try {
      app_.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      if (e.get_exit_code() == 0) return app_.exit(e);  // --help, --version
      return Fail(std::string(e.what()) + " (--help lists the options)", argc, argv);
    }
    for (const auto& [command, run] : runners_)
      if (command->parsed()) return run();
    return ReportFailure("no command ran", 1);  // a registered command without a runner: a bug here
  }

 private:
  // A failure before any command ran: exit 1, as for every other failure (CLI11 would exit
  // 105-109), and --json honoured though parsing did not get to it.
  static int Fail(const std::string& message, int argc, char** argv) {
    for (int i = 1; i < argc; ++i) JsonOutput() = JsonOutput() || std::string(argv[i]) == "--json";
    return ReportFailure(message, 1);
  }

  CLI::App& app_;
  std::vector<std::pair<CLI::App*, Runner>> runners_;
};

}  // namespace cairn::app

#pragma once
// Each subcommand registers itself on the top-level CLI11 app. The callback sets `exit_code`.
#include <string>

#include <CLI/CLI.hpp>

namespace afrlio::tools {

struct CommandResult {
  int exit_code = 0;
};

void register_run(CLI::App& app, CommandResult& result);
void register_compare(CLI::App& app, CommandResult& result);
void register_montecarlo(CLI::App& app, CommandResult& result);
void register_eval(CLI::App& app, CommandResult& result);
void register_render(CLI::App& app, CommandResult& result);
void register_validate(CLI::App& app, CommandResult& result);
void register_simulate(CLI::App& app, CommandResult& result);
void register_bench(CLI::App& app, CommandResult& result);

// --method and --gps as `run` and `montecarlo` take them (../shared/spec/cli.md), checked against
// the method and policy names.
inline void add_method_and_gps_flags(CLI::App& cmd, std::string& method, std::string& gps) {
  cmd.add_option("--method", method, "afrlio | lio | rio | lrio (default afrlio)")
      ->check(CLI::IsMember({"afrlio", "lio", "rio", "lrio"}));
  cmd.add_option("--gps", gps, "adaptive | threshold | constant | off (default adaptive)")
      ->check(CLI::IsMember({"adaptive", "threshold", "constant", "off"}));
}

// Exit codes (../shared/spec/cli.md): 0 done, 2 bad input, 1 any other failure.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

}  // namespace afrlio::tools

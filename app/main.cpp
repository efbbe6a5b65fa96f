// knurl: renders surface detail (bump, normal, parallax, relief, displacement mapping) on the CPU.
// Every failure becomes one line on stderr and exit code 1 (2 for command-line usage errors).
#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "app/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"knurl: a CPU SIMD tile rasterizer for bump, normal, parallax, relief and displacement mapping"};
  app.require_subcommand(1);
  std::map<std::string, knurl::cli::Command> commands;
  commands["render"] = knurl::cli::AddRenderCommand(app);
  commands["bench"] = knurl::cli::AddBenchCommand(app);
  commands["list"] = knurl::cli::AddListCommand(app);
  commands["diff"] = knurl::cli::AddDiffCommand(app);
  commands["compare"] = knurl::cli::AddCompareCommand(app);
  commands["reference"] = knurl::cli::AddReferenceCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "knurl: %s (see knurl --help)\n", e.what());
    return 2;
  }
  try {
    for (CLI::App* sub : app.get_subcommands()) return commands.at(sub->get_name())();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "knurl: %s\n", e.what());
    return 1;
  }
  return 0;
}

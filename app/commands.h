// The knurl subcommands. Each registers its options on the CLI11 app and returns a callable that
// runs it; errors are thrown and turned into one stderr line by main().
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

#include "reference/reference_renderer.h"

namespace knurl::cli {

using Command = std::function<int()>;

Command AddRenderCommand(CLI::App& app);
Command AddBenchCommand(CLI::App& app);
Command AddListCommand(CLI::App& app);
Command AddDiffCommand(CLI::App& app);
Command AddCompareCommand(CLI::App& app);
Command AddReferenceCommand(CLI::App& app);

// The reference's sampling options (--samples, --step), shared by `reference` and
// `compare --reference`.
void AddReferenceOptions(CLI::App& command, ReferenceSettings& settings);

}  // namespace knurl::cli

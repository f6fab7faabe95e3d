#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace tessera::cli {

// Each subcommand registers its options and returns the action run after parsing.
std::function<int()> addRenderCommand(CLI::App& app);
std::function<int()> addBatchCommand(CLI::App& app);

} // namespace tessera::cli

// The subcommands of the `normals` program: each registers its options and returns the function that runs it.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace normals::cli {

// Runs a parsed subcommand; returns the process exit code.
using Command = std::function<int()>;

Command add_compute_command(CLI::App& app);
Command add_generate_command(CLI::App& app);
Command add_compare_command(CLI::App& app);
Command add_accuracy_command(CLI::App& app);
Command add_render_command(CLI::App& app);
Command add_preview_command(CLI::App& app);
Command add_demo_command(CLI::App& app);
Command add_implicit_command(CLI::App& app);

}  // namespace normals::cli

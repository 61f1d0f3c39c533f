// Parsing shared by the subcommands: NAME=VALUE surface parameters and comma-separated lists.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace normals::cli {

// "R=1" -> ("R", 1). Throws CLI::ValidationError naming `option` for anything else.
std::vector<std::pair<std::string, double>> parse_parameters(const std::vector<std::string>& texts,
                                                             const std::string& option);

// "a, b, c"
std::string join_names(std::span<const std::string_view> names);

// Splits each text at commas ("16,32" "64" -> 16, 32, 64), dropping empty pieces.
std::vector<std::string> split_list(const std::vector<std::string>& texts);

}  // namespace normals::cli

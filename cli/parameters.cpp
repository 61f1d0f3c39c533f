#include "parameters.h"

#include <charconv>

#include <CLI/CLI.hpp>

namespace normals::cli {

std::vector<std::pair<std::string, double>> parse_parameters(const std::vector<std::string>& texts,
                                                             const std::string& option) {
  std::vector<std::pair<std::string, double>> settings;
  for (const std::string& text : texts) {
    const std::size_t equals = text.find('=');
    double value = 0;
    const char* begin = equals == std::string::npos ? nullptr : text.data() + equals + 1;
    const char* end = text.data() + text.size();
    if (equals == 0 || !begin || begin == end || std::from_chars(begin, end, value).ptr != end)
      throw CLI::ValidationError(option, "'" + text + "' is not NAME=NUMBER");
    settings.emplace_back(text.substr(0, equals), value);
  }
  return settings;
}

std::string join_names(std::span<const std::string_view> names) {
  std::string text;
  for (const std::string_view n : names) text += (text.empty() ? "" : ", ") + std::string(n);
  return text;
}

std::vector<std::string> split_list(const std::vector<std::string>& texts) {
  std::vector<std::string> items;
  for (const std::string& text : texts) {
    std::size_t start = 0;
    while (start <= text.size()) {
      const std::size_t comma = std::min(text.find(',', start), text.size());
      if (comma > start) items.push_back(text.substr(start, comma - start));
      start = comma + 1;
    }
  }
  return items;
}

}  // namespace normals::cli

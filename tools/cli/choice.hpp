// Enumerated options ("--method {contract,bisect}"): the names are shown in
// --help, matched without regard to case, and a wrong value is rejected by the
// parser with "--method: 'foo' is not one of {contract,bisect}" (exit 2).
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace setloc::cli {

// "{contract,bisect}" for the names, in their order.
std::string choice_list(const std::vector<std::string>& names);

// Index of text among names, case-insensitively; names.size() when absent.
std::size_t find_choice(const std::vector<std::string>& names, const std::string& text);

// The validator that accepts exactly the names (and keeps the matched spelling).
CLI::Validator choice_validator(std::vector<std::string> names);

// Adds `name` to cmd, setting *target to the value of the chosen name. The
// current *target is shown as the default when it has a name.
template <class T>
CLI::Option* add_choice(CLI::App* cmd, const std::string& name, T* target,
                        std::vector<std::pair<std::string, T>> choices,
                        const std::string& description) {
  std::vector<std::string> names;
  std::string default_name;
  for (const auto& [n, value] : choices) {
    names.push_back(n);
    if (value == *target && default_name.empty()) default_name = n;
  }
  CLI::Option* opt = cmd->add_option_function<std::string>(
      name,
      [target, choices, names](const std::string& text) {
        *target = choices[find_choice(names, text)].second;
      },
      description);
  opt->check(choice_validator(names));
  opt->type_name(choice_list(names));
  if (!default_name.empty()) opt->default_str(default_name);
  return opt;
}

}  // namespace setloc::cli

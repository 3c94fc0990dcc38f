#include "cli/choice.hpp"

#include <cctype>

namespace setloc::cli {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::string choice_list(const std::vector<std::string>& names) {
  std::string out = "{";
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? "," : "") + names[i];
  return out + "}";
}

std::size_t find_choice(const std::vector<std::string>& names, const std::string& text) {
  const std::string wanted = lower(text);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (lower(names[i]) == wanted) return i;
  }
  return names.size();
}

CLI::Validator choice_validator(std::vector<std::string> names) {
  // An empty description: the option's type name already lists the names.
  return CLI::Validator(
      [names](std::string& text) -> std::string {
        const std::size_t i = find_choice(names, text);
        if (i == names.size()) return "'" + text + "' is not one of " + choice_list(names);
        text = names[i];
        return {};
      },
      "", "choice");
}

}  // namespace setloc::cli

// Bad user input is an exception that says what is wrong and where (a JSON
// path such as "stops[2].measurements", a field name, FILE:LINE:COLUMN,
// "sivia::PaverOptions"); "no answer" is never an exception but a status in the
// result. It is the one exception family for bad input: sivia/, the engine and
// the command line throw it, and the command line reports it with exit code 2.
// It lives in the interval core so that every layer throws the same type.
#pragma once

#include <stdexcept>
#include <string>

namespace setloc {

class InvalidInput : public std::invalid_argument {
 public:
  InvalidInput(std::string where, const std::string& what)
      : std::invalid_argument(where + ": " + what), where_(std::move(where)) {}
  // A message that already starts with its place ("scene.json:3:7: ...").
  explicit InvalidInput(const std::string& message) : std::invalid_argument(message) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

}  // namespace setloc

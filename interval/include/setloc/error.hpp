// Bad user input is an exception that says what is wrong and where (a JSON
// path such as "stops[2].measurements", a field name, "sivia::PaverOptions");
// "no answer" is never an exception but a status in the result. It lives in
// the interval core so that every layer (sivia/, the engine) throws the same
// type and callers catch one.
#pragma once

#include <stdexcept>
#include <string>

namespace setloc {

class InvalidInput : public std::invalid_argument {
 public:
  InvalidInput(std::string where, const std::string& what)
      : std::invalid_argument(where + ": " + what), where_(std::move(where)) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

}  // namespace setloc

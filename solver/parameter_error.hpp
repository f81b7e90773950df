// A bad parameter value: names the field and the allowed range. Thrown by the parameter
// table (parameters.cpp) and by the solver where a value only turns out wrong on the
// specimen (e.g. a given specimen without a top row). The CLI prints it and exits
// non-zero; the API answers 400 with {"error": {"code", "message", "field"}}.
#pragma once

#include <stdexcept>
#include <string>

namespace porodem {

class ParameterError : public std::invalid_argument {
 public:
  ParameterError(std::string field, const std::string& message)
      : std::invalid_argument(message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

}  // namespace porodem

// A refused parameter value, typed so that every caller passes it on unchanged: the CLI
// prints what(), jobs/ carries code, field and message into the API's 400/422 body
// {"error": {"code", "message", "field"}}. Thrown by the parameter table (parameters.cpp)
// and by the solver where a value only turns out wrong on the specimen (e.g. a given
// specimen without a top row).
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace porodem {

class ParameterError : public std::invalid_argument {
 public:
  // What is wrong. The names are the API's error codes (code_name()), so keep them stable.
  enum class Code {
    unknown_field,       // no such parameter
    wrong_type,          // a string where a number belongs, a list, true, ...
    out_of_range,        // outside the field's range or choices
    invalid_value,       // fields that do not fit together, or a specimen that cannot run
    too_many_particles,  // the specimen exceeds kMaxParticlesPerJob
  };

  ParameterError(Code code, std::string field, const std::string& message)
      : std::invalid_argument(message), code_(code), field_(std::move(field)) {}
  Code code() const { return code_; }
  std::string_view code_name() const {
    switch (code_) {
      case Code::unknown_field: return "unknown_field";
      case Code::wrong_type: return "wrong_type";
      case Code::out_of_range: return "out_of_range";
      case Code::invalid_value: return "invalid_value";
      case Code::too_many_particles: return "too_many_particles";
    }
    return "invalid_value";
  }
  // The field as the caller named it ("saturation", "base.width_mm"); empty for the whole.
  const std::string& field() const { return field_; }

 private:
  Code code_;
  std::string field_;
};

}  // namespace porodem

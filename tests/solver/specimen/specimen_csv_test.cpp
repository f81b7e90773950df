// Specimen CSV export/import: bit-exact round trip and clear errors with line numbers.
#include <gtest/gtest.h>

#include <sstream>

#include "model_parameters.hpp"
#include "parameters.hpp"
#include "solver/test_support.hpp"
#include "specimen/specimen_csv.hpp"

namespace porodem {
namespace {

Specimen sample() {
  return generate_specimen(to_model(test::square_specimen(12, 2)).specimen);
}

TEST(SpecimenCsv, RoundTripIsBitExact) {
  const Specimen s = sample();
  std::stringstream io;
  write_specimen_csv(io, s);
  EXPECT_EQ(io.str().rfind("x,y,r,weak,role\n", 0), 0u);
  const Specimen t = read_specimen_csv(io, s.width, s.height);
  EXPECT_EQ(t.x, s.x);
  EXPECT_EQ(t.y, s.y);
  EXPECT_EQ(t.radius, s.radius);
  EXPECT_EQ(t.weak, s.weak);
  EXPECT_EQ(t.role, s.role);
  EXPECT_EQ(t.width, s.width);
  EXPECT_EQ(t.height, s.height);
}

std::string error_of(const std::string& text) {
  std::istringstream in(text);
  try {
    read_specimen_csv(in, 0.01, 0.01);
  } catch (const SpecimenFormatError& e) {
    return e.what();
  }
  return "";
}

TEST(SpecimenCsv, ErrorsNameTheLine) {
  const std::string ok = "x,y,r,weak,role\n0.001,0.001,0.0005,0,1\n0.001,0.009,0.0005,0,2\n";
  EXPECT_EQ(error_of(ok), "");
  EXPECT_NE(error_of("x,y,radius\n").find("line 1"), std::string::npos);
  EXPECT_NE(error_of("x,y,r,weak,role\n0.001,0.001,0.0005,0,1\n0.001,abc,0.0005,0,2\n")
                .find("line 3: y is not a number"),
            std::string::npos);
  EXPECT_NE(error_of("x,y,r,weak,role\n0.001,0.001,0.0005,0\n").find("line 2: expected 5 fields"),
            std::string::npos);
  EXPECT_NE(error_of("x,y,r,weak,role\n0.001,0.001,0.0005,2,1\n").find("line 2: weak"),
            std::string::npos);
  EXPECT_NE(error_of("x,y,r,weak,role\n0.001,0.001,0.0005,0,7\n").find("line 2: role"),
            std::string::npos);
  EXPECT_NE(error_of("x,y,r,weak,role\n0.02,0.001,0.0005,0,1\n").find("outside the box"),
            std::string::npos);
  EXPECT_NE(error_of("x,y,r,weak,role\n0.001,0.001,-1,0,1\n").find("line 2: r must be positive"),
            std::string::npos);
  EXPECT_NE(error_of("x,y,r,weak,role\n0.001,0.001,0.0005,0,1\n").find("top"), std::string::npos);
  EXPECT_NE(error_of("").find("empty file"), std::string::npos);
}

}  // namespace
}  // namespace porodem

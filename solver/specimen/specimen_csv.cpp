#include "specimen/specimen_csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <string_view>

namespace porodem {
namespace {

std::string shortest(double v) {
  std::array<char, 32> buf{};
  auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), end);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string without_blanks(std::string_view row) {
  std::string compact;
  for (char c : row)
    if (c != ' ' && c != '\t') compact += c;
  return compact;
}

[[noreturn]] void fail(std::size_t line, const std::string& what) {
  throw SpecimenFormatError("specimen CSV line " + std::to_string(line) + ": " + what);
}

double number(std::string_view field, std::size_t line, const char* name) {
  field = trim(field);
  double v = 0;
  auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (ec != std::errc() || ptr != field.data() + field.size() || field.empty())
    fail(line, std::string(name) + " is not a number: \"" + std::string(field) + "\"");
  return v;
}

}  // namespace

void write_specimen_csv(std::ostream& out, const Specimen& s) {
  out << "x,y,r,weak,role\n";
  for (std::size_t i = 0; i < s.size(); ++i)
    out << shortest(s.x[i]) << ',' << shortest(s.y[i]) << ',' << shortest(s.radius[i]) << ','
        << int(s.weak[i]) << ',' << int(s.role[i]) << '\n';
  if (!s.bonds.has_state()) return;
  const BondTable& b = s.bonds;
  out << "a,b,u0,fs,broken\n";
  for (std::size_t k = 0; k < b.size(); ++k)
    out << b.a[k] << ',' << b.b[k] << ',' << shortest(b.u0[k]) << ',' << shortest(b.shear_force[k])
        << ',' << int(b.broken[k]) << '\n';
}

Specimen read_specimen_csv(std::istream& in, double width, double height) {
  Specimen s;
  s.width = width;
  s.height = height;
  std::string text;
  std::size_t line = 0;
  bool header = false;
  bool has_bottom = false, has_top = false, bond_section = false;
  while (std::getline(in, text)) {
    ++line;
    const std::string_view row = trim(text);
    if (row.empty()) continue;
    if (!header) {
      if (without_blanks(row) != "x,y,r,weak,role")
        fail(line, "expected the header \"x,y,r,weak,role\", got \"" + std::string(row) + "\"");
      header = true;
      continue;
    }
    std::array<std::string_view, 5> f;
    std::size_t count = 0, start = 0;
    for (std::size_t k = 0; k <= row.size(); ++k) {
      if (k == row.size() || row[k] == ',') {
        if (count < f.size()) f[count] = row.substr(start, k - start);
        ++count;
        start = k + 1;
      }
    }
    if (!bond_section && count == 5 && without_blanks(row) == "a,b,u0,fs,broken") {
      bond_section = true;
      continue;
    }
    if (bond_section) {
      if (count != 5) fail(line, "expected 5 fields (a,b,u0,fs,broken), got " + std::to_string(count));
      const double a = number(f[0], line, "a"), b = number(f[1], line, "b");
      const double n = static_cast<double>(s.size());
      if (!(a >= 0 && b > a && b < n && a == std::floor(a) && b == std::floor(b)))
        fail(line, "bond particles must be indices 0 <= a < b < " + std::to_string(s.size()) +
                       ", got " + std::string(trim(f[0])) + ", " + std::string(trim(f[1])));
      const auto ia = static_cast<std::int32_t>(a), ib = static_cast<std::int32_t>(b);
      BondTable& t = s.bonds;
      if (!t.a.empty() && !(t.a.back() < ia || (t.a.back() == ia && t.b.back() < ib)))
        fail(line, "bonds must be sorted by (a, b) without repeats");
      const double u0 = number(f[2], line, "u0"), fs = number(f[3], line, "fs");
      const double broken = number(f[4], line, "broken");
      if (!std::isfinite(u0) || !std::isfinite(fs)) fail(line, "u0 and fs must be finite");
      if (broken != 0 && broken != 1) fail(line, "broken must be 0 or 1, got " + std::string(trim(f[4])));
      t.a.push_back(ia);
      t.b.push_back(ib);
      t.u0.push_back(u0);
      t.shear_force.push_back(fs);
      t.broken.push_back(static_cast<std::uint8_t>(broken));
      continue;
    }
    if (count != 5) fail(line, "expected 5 fields (x,y,r,weak,role), got " + std::to_string(count));
    const double x = number(f[0], line, "x"), y = number(f[1], line, "y");
    const double r = number(f[2], line, "r");
    const double weak = number(f[3], line, "weak"), role = number(f[4], line, "role");
    if (!(x >= 0 && x <= width && y >= 0 && y <= height))
      fail(line, "centre (" + shortest(x) + ", " + shortest(y) + ") m lies outside the box [0, " +
                     shortest(width) + "] x [0, " + shortest(height) +
                     "] m (set width_mm/height_mm to the specimen's size)");
    if (!(r > 0) || r > 0.5 * std::min(width, height))
      fail(line, "r must be positive and below half the box, got " + shortest(r));
    if (weak != 0 && weak != 1) fail(line, "weak must be 0 or 1, got " + std::string(trim(f[3])));
    if (role != 0 && role != 1 && role != 2 && role != 3)
      fail(line, "role must be 0 (free), 1 (bottom), 2 (top) or 3 (fixed), got " +
                     std::string(trim(f[4])));
    s.x.push_back(x);
    s.y.push_back(y);
    s.radius.push_back(r);
    s.weak.push_back(static_cast<std::uint8_t>(weak));
    s.role.push_back(static_cast<std::uint8_t>(role));
    has_bottom = has_bottom || role == 1 || role == 3;
    has_top = has_top || role == 2;
  }
  if (!header) fail(line + 1, "empty file: expected the header \"x,y,r,weak,role\"");
  if (s.size() == 0) fail(line + 1, "no particles");
  if (!has_bottom || !has_top)
    fail(line + 1, "the specimen needs at least one bottom (role 1 or 3) and one top (role 2) particle");
  return s;
}

}  // namespace porodem

#include "jobs/text_utilities.hpp"

#include <fstream>
#include <sstream>

namespace porodem {
namespace fs = std::filesystem;

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) parts.push_back(part);
  if (!s.empty() && s.back() == sep) parts.emplace_back();
  return parts;
}

std::vector<std::string> non_blank_lines(const std::string& s) {
  std::vector<std::string> out;
  for (auto& l : split(s, '\n'))
    if (!trim(l).empty()) out.push_back(trim(l));
  return out;
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

std::string last_lines(const std::string& text, std::size_t count, std::size_t max_chars) {
  std::vector<std::string> all = split(text, '\n');
  while (!all.empty() && trim(all.back()).empty()) all.pop_back();
  const std::size_t from = all.size() > count ? all.size() - count : 0;
  std::string out = join(std::vector<std::string>(all.begin() + static_cast<long>(from), all.end()), "\n");
  if (out.size() > max_chars) out = "..." + out.substr(out.size() - max_chars);
  return out;
}

std::string as_shown(const std::string& text) {
  std::string out;
  for (const auto& line : split(text, '\n')) {
    std::string shown = line;
    for (auto cr = shown.find_last_of('\r'); cr != std::string::npos; cr = shown.find_last_of('\r')) {
      const std::string after = shown.substr(cr + 1);
      if (!trim(after).empty()) {
        shown = after;
        break;
      }
      shown.erase(cr);
    }
    out += trim(shown).empty() ? "" : shown + "\n";
  }
  return out;
}

std::string markup_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::optional<std::string> read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::optional<std::string> read_tail(const fs::path& p, std::size_t bytes) {
  std::ifstream in(p, std::ios::binary | std::ios::ate);
  if (!in) return std::nullopt;
  const auto size = static_cast<std::size_t>(in.tellg());
  const std::size_t from = size > bytes ? size - bytes : 0;
  in.seekg(static_cast<std::streamoff>(from));
  std::string text(size - from, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}

}  // namespace porodem

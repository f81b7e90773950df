#include "http/static_files.hpp"

#include <filesystem>
#include <map>

#include "api/http_message.hpp"

namespace porodem::server {
namespace fs = std::filesystem;

std::string content_type_for(std::string_view file_name) {
  static const std::map<std::string, std::string, std::less<>> types = {
      {".html", "text/html; charset=utf-8"}, {".htm", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"}, {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"}, {".json", "application/json"},
      {".map", "application/json"}, {".svg", "image/svg+xml"}, {".png", "image/png"},
      {".jpg", "image/jpeg"}, {".jpeg", "image/jpeg"}, {".gif", "image/gif"},
      {".ico", "image/x-icon"}, {".webp", "image/webp"}, {".wasm", "application/wasm"},
      {".woff", "font/woff"}, {".woff2", "font/woff2"}, {".ttf", "font/ttf"},
      {".txt", "text/plain; charset=utf-8"}, {".csv", "text/csv; charset=utf-8"},
      {".xml", "application/xml"}};
  const auto dot = file_name.rfind('.');
  if (dot != std::string_view::npos) {
    std::string ext(file_name.substr(dot));
    for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (auto it = types.find(ext); it != types.end()) return it->second;
  }
  return "application/octet-stream";
}

StaticLookup find_static_file(const std::string& web_dir, std::string_view url_path) {
  StaticLookup out;
  if (web_dir.empty()) return out;
  const auto decoded = api::percent_decode(url_path.substr(0, url_path.find('?')), false);
  if (!decoded) {
    out.status = 403;
    return out;
  }
  std::string path = *decoded;
  if (path.find('\0') != std::string::npos || path.find('\\') != std::string::npos) {
    out.status = 403;
    return out;
  }
  std::string relative;
  for (const auto& seg : api::split_path(path)) {
    if (seg == ".." || seg == "." || seg.find('/') != std::string::npos) {
      out.status = 403;
      return out;
    }
    if (!relative.empty()) relative.push_back('/');
    relative.append(seg);
  }
  if (relative.empty() || path.back() == '/') {
    if (!relative.empty()) relative.push_back('/');
    relative.append("index.html");
  }
  std::error_code ec;
  const fs::path root = fs::canonical(web_dir, ec);
  if (ec) return out;
  const fs::path file = fs::weakly_canonical(root / relative, ec);
  if (ec) return out;
  const auto r = root.string(), f = file.string();
  if (f.size() <= r.size() || f.compare(0, r.size(), r) != 0 || f[r.size()] != '/') {
    out.status = 403;  // a link that points outside the web folder
    return out;
  }
  if (!fs::is_regular_file(file, ec)) return out;
  out.status = 200;
  out.file = f;
  out.content_type = content_type_for(f);
  return out;
}

}  // namespace porodem::server

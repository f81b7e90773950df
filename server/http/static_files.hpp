// The web front end's files: URL path -> file under the web folder, refusing every path
// that could leave it (.., encoded separators, NUL, symlinks pointing outside).
#pragma once

#include <string>
#include <string_view>

namespace porodem::server {

struct StaticLookup {
  int status = 404;          // 200, 403 (path refused) or 404
  std::string file;          // set when 200
  std::string content_type;
};

StaticLookup find_static_file(const std::string& web_dir, std::string_view url_path);
std::string content_type_for(std::string_view file_name);

}  // namespace porodem::server

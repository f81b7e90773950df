// Small text and file helpers: those of the Slurm code (slurm_cluster.cpp,
// slurm_task_report.cpp), what it needs to read the files and the command output a cluster
// leaves behind, and markup escaping (the XDMF of result_layout.cpp, the HTML report).
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace porodem {

std::string trim(std::string s);  // spaces, tabs, CR and LF at both ends
// Parts between `sep`s; a trailing `sep` gives a trailing empty part.
std::vector<std::string> split(const std::string& s, char sep);
// The lines of `s`, trimmed, blank ones left out.
std::vector<std::string> non_blank_lines(const std::string& s);
std::string join(const std::vector<std::string>& v, const std::string& sep);
// Quoted for bash: single quotes, with embedded ones closed and escaped.
std::string shell_quote(const std::string& s);
// The last `count` lines (trailing blank ones dropped), cut to the last `max_chars`
// characters ("..." in front).
std::string last_lines(const std::string& text, std::size_t count, std::size_t max_chars);
// A log as a terminal shows it: of a line rewritten with carriage returns (the progress
// line of `porodem run`), only the last version.
std::string as_shown(const std::string& text);

// & < > " ' as entities: text safe inside XML or HTML elements and quoted attributes.
std::string markup_escape(const std::string& s);

// The whole file; nullopt when it cannot be opened.
std::optional<std::string> read_file(const std::filesystem::path& p);
// The last `bytes` of a file that may be long (a log).
std::optional<std::string> read_tail(const std::filesystem::path& p, std::size_t bytes);

}  // namespace porodem

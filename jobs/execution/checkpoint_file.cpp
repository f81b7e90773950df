#include "jobs/execution/checkpoint_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "build_stamp.hpp"

namespace porodem {
namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "porodem-checkpoint";
constexpr int kVersion = 1;

// FNV-1a, 64 bits: a checksum against truncation and bit rot, not against an adversary.
std::string fnv1a64(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

// The byte order and sizes the state's raw numbers were written with.
nlohmann::json platform() {
  const std::uint32_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return {{"byte_order", first == 1 ? "little" : "big"},
          {"size_t", sizeof(std::size_t)},
          {"double", sizeof(double)}};
}

[[noreturn]] void fail(const std::string& what, const fs::path& p) {
  throw std::runtime_error("checkpoint: cannot " + what + " " + p.string() + ": " + std::strerror(errno));
}

void write_all(int fd, const std::string& bytes, const fs::path& p) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write", p);
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

fs::path checkpoint_path_of(const fs::path& result_path) { return result_path.string() + ".checkpoint"; }
fs::path final_state_path_of(const fs::path& result_path) { return result_path.string() + ".final-state"; }

void write_checkpoint_file(const fs::path& path, const RunCheckpoint& c, const Parameters& params) {
  const nlohmann::json header = {{"format", kFormat},
                                 {"version", kVersion},
                                 {"solver_id", solver_identity()},
                                 {"inputs", resumable_inputs(params)},
                                 {"step", c.step},
                                 {"time_s", c.time},
                                 {"strain", c.strain},
                                 {"wall_s", c.wall_time},
                                 {"final", c.final},
                                 {"platform", platform()},
                                 {"state_bytes", c.state.size()},
                                 {"state_fnv1a64", fnv1a64(c.state)}};
  const fs::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("create", tmp);
  try {
    write_all(fd, header.dump() + "\n", tmp);
    write_all(fd, c.state, tmp);
    if (::fsync(fd) != 0) fail("sync", tmp);
  } catch (...) {
    ::close(fd);
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  if (::close(fd) != 0) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    fail("close", tmp);
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("checkpoint: cannot rename " + tmp.string() + " to " + path.string());
  }
  // The rename itself reaches the disk only with its folder.
  const int dir = ::open(path.parent_path().empty() ? "." : path.parent_path().c_str(), O_RDONLY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

CheckpointRead read_checkpoint_file(const fs::path& path, const Parameters& params) {
  CheckpointRead out;
  std::error_code ec;
  if (!fs::exists(path, ec)) return out;
  auto refuse = [&](const std::string& why) {
    out.refused = why;
    return out;
  };
  std::ifstream in(path, std::ios::binary);
  if (!in) return refuse("it cannot be read");
  std::string line;
  if (!std::getline(in, line)) return refuse("it is empty");
  nlohmann::json h;
  try {
    h = nlohmann::json::parse(line);
  } catch (const nlohmann::json::exception&) {
    return refuse("its header is not JSON (not a checkpoint, or corrupt)");
  }
  if (!h.is_object() || h.value("format", "") != kFormat) return refuse("it is not a PoroDEM checkpoint");
  if (h.value("version", 0) != kVersion)
    return refuse("it has format version " + h["version"].dump() + ", this build reads " + std::to_string(kVersion));
  if (h.value("solver_id", "") != solver_identity())
    return refuse("it was written by solver " + h.value("solver_id", std::string("?")) + ", this is " + solver_identity());
  if (h.value("platform", nlohmann::json()) != platform()) return refuse("it was written on another platform");
  if (const std::string field = differing_input(h.value("inputs", nlohmann::json()), params); !field.empty())
    return refuse("it was written for other inputs (" + field + " differs)");
  RunCheckpoint c;
  try {
    c.step = h.at("step").get<std::int64_t>();
    c.time = h.at("time_s").get<double>();
    c.strain = h.at("strain").get<double>();
    c.wall_time = h.at("wall_s").get<double>();
    c.final = h.at("final").get<bool>();
    const auto bytes = h.at("state_bytes").get<std::uint64_t>();
    std::ostringstream body;
    body << in.rdbuf();
    c.state = body.str();
    if (c.state.size() != bytes)
      return refuse("it is truncated (" + std::to_string(c.state.size()) + " of " + std::to_string(bytes) +
                    " state bytes)");
    if (fnv1a64(c.state) != h.at("state_fnv1a64").get<std::string>())
      return refuse("its state fails the checksum (corrupt)");
  } catch (const nlohmann::json::exception&) {
    return refuse("its header lacks a field (corrupt)");
  }
  out.checkpoint = std::move(c);
  return out;
}

}  // namespace porodem

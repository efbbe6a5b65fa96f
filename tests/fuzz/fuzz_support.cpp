#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "tests/fuzz/fuzz_entries.h"

namespace knurl::fuzz {
namespace {

// The process's private input folder, removed when the process exits normally.
struct InputFolder {
  std::filesystem::path path = std::filesystem::temp_directory_path() /
                               ("knurl-fuzz-" + std::to_string(getpid()));
  InputFolder() { std::filesystem::create_directories(path); }
  ~InputFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

}  // namespace

void ExpectErrorLine(const std::string& message, const std::string& prefix) {
  if (message.rfind(prefix, 0) != 0) {
    throw FuzzFinding("error does not start with \"" + prefix + "\": " + message);
  }
  if (message.size() == prefix.size()) throw FuzzFinding("error says nothing after its prefix");
  if (message.find('\n') != std::string::npos) throw FuzzFinding("error spans lines: " + message);
}

std::string WriteInputFile(std::span<const uint8_t> data, const std::string& file_name) {
  static const InputFolder folder;
  const std::filesystem::path path = folder.path / file_name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
  if (!out) throw std::runtime_error("fuzz: cannot write " + path.string());
  return path.string();
}

}  // namespace knurl::fuzz

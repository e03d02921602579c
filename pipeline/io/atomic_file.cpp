#include "pipeline/io/atomic_file.hpp"

#include <atomic>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

namespace pipeline {

void writeAtomically(const std::string& path,
                     const std::function<void(const std::string&)>& write) {
  namespace fs = std::filesystem;
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  const std::string name = "." + target.stem().string() + ".tmp" + std::to_string(::getpid()) +
                           "_" + std::to_string(counter++) + target.extension().string();
  const fs::path temp = target.parent_path() / name;
  try {
    write(temp.string());
    fs::rename(temp, target);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw;
  }
}

void writeFileAtomically(const std::string& path, std::span<const char> bytes) {
  writeAtomically(path, [&](const std::string& temp) {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throw std::runtime_error(path + ": cannot write");
  });
}

}  // namespace pipeline

// Temporary names and renames into place (files.h).
#include "sekiryu/post/files.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace sekiryu::post {
namespace fs = std::filesystem;

std::string temp_path(const std::string& final_path) {
  const fs::path p(final_path);
  return (p.parent_path() / (p.stem().string() + ".tmp" + p.extension().string())).string();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << text;
  f.close();
  if (!f) throw std::runtime_error("cannot write " + path + " (disk full?)");
}

void publish(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

void publish(const std::vector<std::string>& finals) {
  for (const auto& f : finals) publish(temp_path(f), f);
}

void discard(const std::vector<std::string>& finals) {
  for (const auto& f : finals) {
    std::error_code ec;
    fs::remove(temp_path(f), ec);
  }
}

}  // namespace sekiryu::post

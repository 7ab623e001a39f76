#include "io/file_io.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <sys/stat.h>

namespace lfe::sim {

std::vector<uint8_t> readBinaryFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open '" + path + "'");
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

void ensureDirectory(const std::string& dir) {
  struct stat st{};
  if (stat(dir.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode)) throw std::runtime_error("'" + dir + "' exists and is not a directory");
    return;
  }
  if (mkdir(dir.c_str(), 0755) != 0) throw std::runtime_error("cannot create directory '" + dir + "'");
}

void writeTextFile(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::trunc);
  f << text;
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace lfe::sim

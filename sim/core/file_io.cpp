#include "core/file_io.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>

namespace lfe::sim {

std::vector<uint8_t> readBinaryFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open '" + path + "'");
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace lfe::sim

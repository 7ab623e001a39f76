// File helpers shared by the host test runners (no CppUTest macros here: include before it).
#pragma once

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace lfe::test {

// A fresh directory /tmp/<prefix>-XXXXXX; throws if it cannot be made.
inline std::string tempDir(const std::string& prefix) {
  std::string t = "/tmp/" + prefix + "-XXXXXX";
  if (mkdtemp(&t[0]) == nullptr) throw std::runtime_error("cannot make a directory like " + t);
  return t;
}

// The whole file as bytes; throws naming it if it cannot be opened.
inline std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open '" + path + "'");
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace lfe::test

// Helpers of the ground file tests (no CppUTest macros here: include before it).
#pragma once

#include <exception>
#include <fstream>
#include <functional>
#include <string>

#include "support/files.hpp"

namespace lfe::test {

inline void writeText(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// The message of what f throws, "" if it throws nothing.
inline std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// text with the first occurrence of from replaced by to (from must occur).
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("'" + from + "' not in the text");
  return text.replace(at, from.size(), to);
}

}  // namespace lfe::test

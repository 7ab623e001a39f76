// Small host file helpers shared by the tools.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lfe::sim {

// The whole file; throws std::runtime_error naming it when it cannot be opened.
std::vector<uint8_t> readBinaryFile(const std::string& path);

// Writes text to a file (replacing it); throws naming it when that fails.
void writeTextFile(const std::string& path, const std::string& text);

// Creates a directory if missing; throws naming it when that fails or when it is a file.
void ensureDirectory(const std::string& dir);

}  // namespace lfe::sim

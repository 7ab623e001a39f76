// Small host file helpers shared by the tools.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lfe::sim {

// The whole file; throws std::runtime_error naming it when it cannot be opened.
std::vector<uint8_t> readBinaryFile(const std::string& path);

}  // namespace lfe::sim

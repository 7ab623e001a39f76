// Model files (JSON, docs/icd/model-file.md): what the ground fits write and `lfe-ground table
// build` reads. Conversion to and from the coefficient table (fsw/table, the one codec).
#pragma once

#include <string>

#include "table/table.hpp"

namespace lfe::sim {

// The sets, phase and coverage of one model file, as a (partial) table: table_id and the validity
// window are left 0 for the table builder to set. Throws std::runtime_error naming the file and
// the field on any error.
CoefficientTable loadModelFile(const std::string& path);
void saveModelFile(const std::string& path, const CoefficientTable& table);

// Stable names: "AB", "AC", "BC", "A", "B", "C", "ABC", "Ext".
const char* setName(SetId id);

}  // namespace lfe::sim

#include "io/line_reader.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace lfe::sim {

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string::size_type from = 0;
  for (;;) {
    const std::string::size_type comma = line.find(',', from);
    cells.push_back(line.substr(from, comma == std::string::npos ? std::string::npos : comma - from));
    if (comma == std::string::npos) return cells;
    from = comma + 1;
  }
}

LineReader::LineReader(const std::string& path, const std::string& what) : in_(path), path_(path), what_(what) {
  if (!in_) throw std::runtime_error("cannot open " + what_ + " '" + path_ + "'");
}

bool LineReader::next(std::string& line) {
  if (!std::getline(in_, line)) return false;
  ++line_;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

std::vector<std::string> LineReader::keyed(const std::string& key, size_t n) {
  std::string line;
  if (!next(line)) failAt(line_ + 1, key, "missing (the file ends before it)");
  std::vector<std::string> cells = splitCells(line);
  if (cells[0] != key) fail(key, "expected '" + key + ",...', found '" + line.substr(0, 40) + "'");
  cells.erase(cells.begin());
  if (n == 0 ? cells.empty() : cells.size() != n) {
    fail(key, "expected " + (n == 0 ? std::string("a value") : std::to_string(n) + " value(s)") + ", found " +
                  std::to_string(cells.size()));
  }
  return cells;
}

void LineReader::format(const std::string& format) {
  if (keyed("format", 1)[0] != format) fail("format", "must be " + format);
}

long long LineReader::count(const std::string& key) { return integer(keyed(key, 1)[0], key); }

std::vector<std::string> LineReader::columns(const std::string& header) {
  std::string line;
  if (!next(line) || line != header) fail("", "expected the column header " + header);
  return splitCells(header);
}

void LineReader::expectEnd(const std::string& after) {
  std::string line;
  while (next(line)) {
    if (!line.empty()) fail("", "unexpected line after " + after);
  }
}

void LineReader::fail(const std::string& field, const std::string& why) const { failAt(line_, field, why); }

void LineReader::failAt(int line, const std::string& field, const std::string& why) const {
  std::ostringstream m;
  m << what_ << " '" << path_ << "' line " << line;
  if (!field.empty()) m << " (" << field << ")";
  m << ": " << why;
  throw std::runtime_error(m.str());
}

double LineReader::number(const std::string& cell, const std::string& field) const {
  char* end = nullptr;
  const double x = cell.empty() || std::isspace(static_cast<unsigned char>(cell[0])) ? NAN : std::strtod(cell.c_str(), &end);
  if (!end || *end != '\0' || !std::isfinite(x)) fail(field, "not a finite number: '" + cell + "'");
  return x;
}

long long LineReader::integer(const std::string& cell, const std::string& field) const {
  char* end = nullptr;
  errno = 0;
  const bool digits = !cell.empty() && (std::isdigit(static_cast<unsigned char>(cell[0])) || cell[0] == '-');
  const long long x = digits ? std::strtoll(cell.c_str(), &end, 10) : 0;
  if (!digits || !end || *end != '\0' || errno == ERANGE) fail(field, "not an integer: '" + cell + "'");
  return x;
}

}  // namespace lfe::sim

// The ground's line-oriented text files (control points lfe-gcp-1, camera lfe-camera-1, orbit
// lfe-orbit-1, plan lfe-plan-1): ASCII, one record per line, comma-separated cells. One reader
// that counts the lines, so that every error names the file, the line and the field.
#pragma once

#include <fstream>
#include <string>
#include <vector>

namespace lfe::sim {

// The cells of a line, split at every comma (empty cells kept).
std::vector<std::string> splitCells(const std::string& line);

class LineReader {
 public:
  // what names the kind of file in errors ("camera file"). Throws std::runtime_error
  // "cannot open <what> '<path>'".
  LineReader(const std::string& path, const std::string& what);

  // The next line without its line end (LF; a CR before it is dropped); false at the end.
  bool next(std::string& line);
  // The next line "key,value,..." with exactly n values (n = 0: one or more); returns the values.
  // Fails naming the key when the line is missing, has another key or another count.
  std::vector<std::string> keyed(const std::string& key, size_t n);
  // The first line "format,<format>": fails unless it names exactly that format.
  void format(const std::string& format);
  // The next line "key,<n>" with n a decimal integer: the count of records that follow.
  long long count(const std::string& key);
  // The next line, which must be exactly the column header; returns the column names.
  std::vector<std::string> columns(const std::string& header);
  // Fails unless only empty lines are left.
  void expectEnd(const std::string& after);

  // Throws std::runtime_error "<what> '<path>' line <n> (<field>): <why>" (no field: no brackets),
  // at the line last read or at a given one.
  [[noreturn]] void fail(const std::string& field, const std::string& why) const;
  [[noreturn]] void failAt(int line, const std::string& field, const std::string& why) const;
  // A cell as a finite decimal number (the whole cell, no blanks), or as a decimal integer.
  double number(const std::string& cell, const std::string& field) const;
  long long integer(const std::string& cell, const std::string& field) const;

  int line() const { return line_; }
  const std::string& path() const { return path_; }

 private:
  std::ifstream in_;
  std::string path_, what_;
  int line_ = 0;
};

}  // namespace lfe::sim

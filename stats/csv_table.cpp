#include "stats/csv_table.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>

#include "stats/errors.hpp"

namespace ballast::stats {

namespace {

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

std::vector<std::string> split_line(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(
        trimmed(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return cells;
    start = comma + 1;
  }
}

}  // namespace

CsvTable CsvTable::read(std::istream& in, const std::string& source) {
  CsvTable table;
  table.source_ = source;
  std::string line;
  std::size_t line_number = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.size() >= 3 && line_number == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0)
      line.erase(0, 3);  // BOM
    if (trimmed(line).empty()) continue;
    if (line.find('"') != std::string::npos) {
      throw InputError(source + ": line " + std::to_string(line_number) +
                       ": quoted fields are not supported");
    }
    std::vector<std::string> cells = split_line(line);
    if (!have_header) {
      std::set<std::string> seen;
      for (const std::string& name : cells) {
        if (name.empty())
          throw InputError(source + ": line " + std::to_string(line_number) + ": empty column name");
        if (!seen.insert(name).second) throw InputError(source + ": column '" + name + "' appears twice");
      }
      table.columns_ = std::move(cells);
      have_header = true;
      continue;
    }
    if (cells.size() != table.columns_.size()) {
      throw InputError(source + ": line " + std::to_string(line_number) + ": " +
                       std::to_string(cells.size()) + " cells, the header has " +
                       std::to_string(table.columns_.size()));
    }
    table.cells_.push_back(std::move(cells));
    table.line_of_row_.push_back(line_number);
  }
  if (!have_header) throw InputError(source + ": empty file, a header row is needed");
  return table;
}

bool CsvTable::has_column(const std::string& name) const {
  return std::find(columns_.begin(), columns_.end(), name) != columns_.end();
}

std::vector<double> CsvTable::numbers(const std::string& name) const {
  const auto it = std::find(columns_.begin(), columns_.end(), name);
  if (it == columns_.end()) throw InputError(source_ + ": no column '" + name + "'");
  const auto column = static_cast<std::size_t>(it - columns_.begin());
  std::vector<double> values;
  for (std::size_t r = 0; r < cells_.size(); ++r) {
    const std::string& cell = cells_[r][column];
    const std::string where = source_ + ": line " + std::to_string(line_of_row_[r]) + ", column " + name;
    if (cell.empty() || cell == "NA" || cell == "NaN") throw InputError(where + ": missing value");
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(cell.c_str(), &end);
    if (end != cell.c_str() + cell.size() || errno == ERANGE || !std::isfinite(value)) {
      throw InputError(where + ": '" + cell + "' is not a number");
    }
    values.push_back(value);
  }
  return values;
}

}  // namespace ballast::stats

#pragma once
/// A small CSV reader for data tables: a header row of column names, then rows of numbers (RFC 4180 without
/// quoted fields). Values are converted when a column is asked for, so a missing value is refused naming its
/// line and column only if that column is used.
#include <istream>
#include <string>
#include <vector>

namespace ballast::stats {

/// The cells of a CSV file as text, by column.
class CsvTable {
 public:
  /// Reads a table; `source` names it in messages. Throws InputError for an empty file, an empty or repeated
  /// column name, or a row with a different number of cells than the header.
  static CsvTable read(std::istream& in, const std::string& source);

  /// The column names in file order.
  const std::vector<std::string>& columns() const { return columns_; }
  /// Number of data rows.
  std::size_t rows() const { return cells_.size(); }
  /// Whether a column exists.
  bool has_column(const std::string& name) const;
  /// A column's values as numbers. Throws InputError naming the source, line and column for a missing cell
  /// or one that is not a finite number, and for an unknown column.
  std::vector<double> numbers(const std::string& name) const;

 private:
  std::string source_;
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> cells_;  ///< rows of cells, trimmed
  std::vector<std::size_t> line_of_row_;         ///< 1-based file line of each row
};

}  // namespace ballast::stats

#pragma once
// Comma-separated tables with a header row (timeline.csv, gps.csv), read by column name so that
// columns may be added or reordered. Cells are trimmed of surrounding blanks; no quoting.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace afrlio::tools {

class CsvTable {
 public:
  // Throws RenderInputError naming the file when it cannot be read, has no header, repeats a
  // column name or has a row whose cell count differs from the header's.
  static CsvTable read(const std::filesystem::path& file);
  static CsvTable parse(std::string_view text, const std::string& name);

  std::size_t rows() const { return lines_.size(); }
  std::optional<std::size_t> column(std::string_view name) const;
  // The column's index; throws RenderInputError naming the file and the column when absent.
  std::size_t require(std::string_view name) const;

  const std::string& cell(std::size_t row, std::size_t col) const {
    return cells_[row * header_.size() + col];
  }
  // A number: an empty cell or "nan" (any case) is NaN; anything else must be a whole decimal
  // number, or RenderInputError names "FILE:LINE: column C".
  double number(std::size_t row, std::size_t col) const;
  // Throws RenderInputError "FILE:LINE: column C has VALUE; WHAT".
  [[noreturn]] void fail(std::size_t row, std::size_t col, const std::string& what) const;

 private:
  std::string name_;
  std::vector<std::string> header_;
  std::vector<std::string> cells_;   // row-major
  std::vector<std::size_t> lines_;   // 1-based file line of each row
};

}  // namespace afrlio::tools

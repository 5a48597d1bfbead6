#include "tools/render/csv_table.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "tools/render/render_error.hpp"

namespace afrlio::tools {
namespace {

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.emplace_back(trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

bool is_nan_word(std::string_view s) {
  if (s.size() != 3 && s.size() != 4) return false;
  if (s.size() == 4 && s[0] != '-' && s[0] != '+') return false;
  const std::string_view w = s.substr(s.size() - 3);
  return std::tolower(static_cast<unsigned char>(w[0])) == 'n' &&
         std::tolower(static_cast<unsigned char>(w[1])) == 'a' &&
         std::tolower(static_cast<unsigned char>(w[2])) == 'n';
}

}  // namespace

CsvTable CsvTable::read(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw RenderInputError(file.string() + " cannot be opened");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), file.string());
}

CsvTable CsvTable::parse(std::string_view text, const std::string& name) {
  CsvTable t;
  t.name_ = name;
  std::size_t line_no = 0, pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (trim(line).empty()) {
      if (end == text.size()) break;
      continue;
    }
    std::vector<std::string> cells = split(line);
    if (t.header_.empty()) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].empty())
          throw RenderInputError(name + ":" + std::to_string(line_no) + ": header column " +
                                 std::to_string(i + 1) + " has no name");
        if (std::find(cells.begin(), cells.begin() + static_cast<std::ptrdiff_t>(i), cells[i]) !=
            cells.begin() + static_cast<std::ptrdiff_t>(i))
          throw RenderInputError(name + ":" + std::to_string(line_no) + ": header repeats column \"" +
                                 cells[i] + "\"");
      }
      t.header_ = std::move(cells);
    } else {
      if (cells.size() != t.header_.size())
        throw RenderInputError(name + ":" + std::to_string(line_no) + ": " +
                               std::to_string(cells.size()) + " cells where the header has " +
                               std::to_string(t.header_.size()));
      for (auto& c : cells) t.cells_.push_back(std::move(c));
      t.lines_.push_back(line_no);
    }
    if (end == text.size()) break;
  }
  if (t.header_.empty()) throw RenderInputError(name + " is empty (no header row)");
  return t;
}

std::optional<std::size_t> CsvTable::column(std::string_view name) const {
  const auto it = std::find(header_.begin(), header_.end(), name);
  if (it == header_.end()) return std::nullopt;
  return static_cast<std::size_t>(it - header_.begin());
}

std::size_t CsvTable::require(std::string_view name) const {
  if (const auto c = column(name)) return *c;
  throw RenderInputError(name_ + " has no column \"" + std::string(name) + "\"");
}

double CsvTable::number(std::size_t row, std::size_t col) const {
  const std::string& s = cell(row, col);
  if (s.empty() || is_nan_word(s)) return std::numeric_limits<double>::quiet_NaN();
  double v = 0.0;
  const char* first = s.data();
  if (*first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) fail(row, col, "not a number");
  return v;
}

void CsvTable::fail(std::size_t row, std::size_t col, const std::string& what) const {
  throw RenderInputError(name_ + ":" + std::to_string(lines_[row]) + ": column \"" +
                         header_[col] + "\" has \"" + cell(row, col) + "\"; " + what);
}

}  // namespace afrlio::tools

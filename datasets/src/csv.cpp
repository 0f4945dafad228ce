// CSV reader and writer, written here rather than using vtkDelimitedTextReader: that reader pads
// or drops ragged rows silently and cannot say on which line a bad value is.
// RFC 4180: comma-separated, fields may be quoted ("a, b" and "" for a quote inside), quoted
// fields may span lines; CRLF or LF line ends; a UTF-8 byte-order mark is skipped.
#include "core/error.h"
#include "core/files.h"
#include "core/text.h"
#include "datasets/readers.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

namespace fcv {
namespace {

namespace fs = std::filesystem;

struct Row {
  int line = 0;  // 1-based line where the row starts
  std::vector<std::string> fields;
  std::vector<bool> quoted;
};

// Splits the whole text into rows. Throws for an unterminated quote or text after a closing quote.
std::vector<Row> split_rows(const std::string& text, const std::string& where) {
  std::vector<Row> rows;
  std::size_t pos = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  int line = 1;
  while (pos < text.size()) {
    Row row;
    row.line = line;
    std::string field;
    bool quoted = false;
    bool row_done = false;
    while (!row_done) {
      field.clear();
      quoted = false;
      if (pos < text.size() && text[pos] == '"') {
        quoted = true;
        const int start_line = line;
        ++pos;
        while (true) {
          if (pos >= text.size()) fail_input(where, "line " + std::to_string(start_line) + ": quoted field is never closed");
          const char c = text[pos++];
          if (c == '"') {
            if (pos < text.size() && text[pos] == '"') {
              field += '"';
              ++pos;
            } else {
              break;
            }
          } else {
            if (c == '\n') ++line;
            field += c;
          }
        }
        if (pos < text.size() && text[pos] != ',' && text[pos] != '\n' && text[pos] != '\r')
          fail_input(where, "line " + std::to_string(line) + ", field " + std::to_string(row.fields.size() + 1) +
                                ": unexpected text after a closing quote");
      } else {
        while (pos < text.size() && text[pos] != ',' && text[pos] != '\n' && text[pos] != '\r') field += text[pos++];
      }
      row.fields.push_back(field);
      row.quoted.push_back(quoted);
      if (pos >= text.size()) {
        row_done = true;
      } else if (text[pos] == ',') {
        ++pos;
      } else {
        if (text[pos] == '\r') ++pos;
        if (pos < text.size() && text[pos] == '\n') ++pos;
        ++line;
        row_done = true;
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

// A finite number, or nothing.
std::optional<double> parse_number(const std::string& field) {
  const std::string s = trim(field);
  if (s.empty()) return std::nullopt;
  const char* begin = s.data();
  if (*begin == '+') ++begin;
  double v = 0;
  const auto r = std::from_chars(begin, s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string column_label(const std::vector<std::string>& header, std::size_t c) {
  return "column " + std::to_string(c + 1) + " '" + header[c] + "'";
}

}  // namespace

Table read_csv(const fs::path& path, const std::vector<std::string>& numeric_columns, EmptyField empty) {
  const std::string where = path.string();
  const std::string text = read_text_file(path);
  std::vector<Row> rows = split_rows(text, where);
  // A blank last line (the file ends with a newline twice) is no row; any other blank line is ragged.
  while (!rows.empty() && rows.back().fields.size() == 1 && rows.back().fields[0].empty() && !rows.back().quoted[0])
    rows.pop_back();
  if (rows.empty()) fail_input(where, "empty file, expected a header row of column names");

  const std::vector<std::string> header = rows.front().fields;
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (trim(header[c]).empty()) fail_input(where, "line 1: column " + std::to_string(c + 1) + " has no name");
    for (std::size_t d = 0; d < c; ++d)
      if (header[d] == header[c]) fail_input(where, "line 1: column name '" + header[c] + "' appears twice");
  }
  std::vector<bool> declared(header.size(), false);
  for (const auto& name : numeric_columns) {
    std::size_t c = 0;
    while (c < header.size() && header[c] != name) ++c;
    if (c == header.size()) fail_input(where, "line 1: expected a numeric column named '" + name + "', the header has no such column");
    declared[c] = true;
  }
  for (std::size_t r = 1; r < rows.size(); ++r) {
    if (rows[r].fields.size() != header.size())
      fail_input(where, "line " + std::to_string(rows[r].line) + ": row has " + std::to_string(rows[r].fields.size()) +
                            " fields, the header has " + std::to_string(header.size()));
  }

  Table table;
  table.name = path.stem().string();
  for (std::size_t c = 0; c < header.size(); ++c) {
    Column col;
    col.name = header[c];
    // Numeric unless some non-empty value is not a number (then text, unless declared numeric).
    bool numeric = true;
    std::size_t first_empty_row = 0;
    for (std::size_t r = 1; r < rows.size(); ++r) {
      const std::string& field = rows[r].fields[c];
      if (trim(field).empty()) {
        if (!first_empty_row) first_empty_row = r;
        continue;
      }
      if (!parse_number(field)) {
        if (declared[c])
          fail_input(where, "line " + std::to_string(rows[r].line) + ", " + column_label(header, c) + ": '" + field +
                                "' is not a number; the column must be numeric");
        numeric = false;
        break;
      }
    }
    if (numeric && first_empty_row) {
      bool all_empty = true;
      for (std::size_t r = 1; r < rows.size() && all_empty; ++r) all_empty = trim(rows[r].fields[c]).empty();
      if (all_empty && !declared[c]) numeric = false;  // an empty column is text
    }
    if (numeric && first_empty_row && empty == EmptyField::Error)
      fail_input(where, "line " + std::to_string(rows[first_empty_row].line) + ", " + column_label(header, c) +
                            ": empty value in a numeric column");
    col.numeric = numeric;
    for (std::size_t r = 1; r < rows.size(); ++r) {
      const std::string& field = rows[r].fields[c];
      if (numeric) col.values.push_back(parse_number(field).value_or(std::numeric_limits<double>::quiet_NaN()));
      else col.text.push_back(field);
    }
    table.columns.push_back(std::move(col));
  }
  return table;
}

namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos && (s.empty() || (s.front() != ' ' && s.back() != ' '))) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string csv_number(double v) {
  if (!std::isfinite(v)) return "";  // missing
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
  return std::string(buf, r.ptr);
}

}  // namespace

void write_csv(const Table& table, const fs::path& path) {
  if (path.extension() != ".csv") fail_input(path.string(), "expected a .csv file name");
  std::ostringstream out;
  for (std::size_t c = 0; c < table.columns.size(); ++c) out << (c ? "," : "") << csv_field(table.columns[c].name);
  out << "\n";
  const std::size_t rows = table.rows();
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      const Column& col = table.columns[c];
      if (col.size() != rows)
        fail_input(path.string(), "column '" + col.name + "' has " + std::to_string(col.size()) + " rows, expected " + std::to_string(rows));
      out << (c ? "," : "") << (col.numeric ? csv_number(col.values[r]) : csv_field(col.text[r]));
    }
    out << "\n";
  }
  write_text_atomically(path, out.str());
}

}  // namespace fcv

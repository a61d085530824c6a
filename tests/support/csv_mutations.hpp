// A generated corpus of damaged CSV files, made from one good file (a header
// and rows): for every column, the column removed, misspelled and given twice;
// for every field, the value empty, text, NaN, infinite, out of range, huge,
// negative, zero, doubly signed, hexadecimal, two numbers, a stray quote; for
// every row, the row removed, duplicated, with a field too many and one too
// few; for the file, empty, only a header, only a comment, with a byte-order
// mark, CRLF line ends, no final line break, a NUL byte, cut after each line.
// Each case says what a refusal must name: the column (or "" when none) and
// the file line (0 when none). The file's own name is named by every refusal.
#pragma once

#include <fmt/format.h>

#include <cstddef>
#include <string>
#include <vector>

namespace cryodrill::test {

struct CsvCase {
  std::string what;    // for messages: "row 2, radius_m = nan"
  std::string text;    // the file
  std::string column;  // a refusal must name it ("" when no column is at fault)
  int line = 0;        // ... and this line of the file (0 when none)
};

// The values put in each field in turn.
inline const std::vector<std::string>& bad_field_values() {
  static const std::vector<std::string> values = {
      "",      "x",      "nan", "NaN",   "inf",  "-inf",        "1e999", "-1e999",
      "1e300", "-1e300", "-1",  "0",     "+-1",  "--1",         "0x10",  "1 2",
      "1e",    "\"1\"",  "1;2", "1.2.3", "true", "\xEF\xBB\xBF"};
  return values;
}

// `header` and `rows` split at commas; rows become file lines 2, 3, ...
inline std::vector<CsvCase> csv_mutations(const std::vector<std::string>& header,
                                          const std::vector<std::vector<std::string>>& rows) {
  const auto join = [](const std::vector<std::string>& fields) {
    std::string line;
    for (std::size_t k = 0; k < fields.size(); ++k)
      line += (k > 0 ? "," : "") + fields[k];
    return line;
  };
  const auto file = [&](const std::vector<std::string>& h,
                        const std::vector<std::vector<std::string>>& r) {
    std::string text = join(h) + "\n";
    for (const auto& row : r)
      text += join(row) + "\n";
    return text;
  };
  const std::string good = file(header, rows);
  std::vector<CsvCase> cases;

  // Columns: removed, misspelled, given twice.
  for (std::size_t c = 0; c < header.size(); ++c) {
    std::vector<std::string> h = header;
    std::vector<std::vector<std::string>> r = rows;
    h.erase(h.begin() + c);
    for (auto& row : r)
      row.erase(row.begin() + c);
    cases.push_back({header[c] + ": column removed", file(h, r), header[c]});
    h = header;
    h[c] += "_typo";
    cases.push_back({header[c] + ": column misspelled", file(h, rows), header[c] + "_typo"});
    h = header;
    r = rows;
    h.push_back(header[c]);
    for (auto& row : r)
      row.push_back(row[c]);
    cases.push_back({header[c] + ": column given twice", file(h, r), header[c]});
  }

  // Fields: every bad value in every field.
  for (std::size_t row = 0; row < rows.size(); ++row) {
    for (std::size_t c = 0; c < header.size(); ++c) {
      for (const std::string& value : bad_field_values()) {
        std::vector<std::vector<std::string>> r = rows;
        r[row][c] = value;
        cases.push_back({fmt::format("row {}, {} = '{}'", row + 1, header[c], value),
                         file(header, r), header[c], static_cast<int>(row) + 2});
      }
    }
  }

  // Rows: removed, duplicated, a field too many, a field too few.
  for (std::size_t row = 0; row < rows.size(); ++row) {
    std::vector<std::vector<std::string>> r = rows;
    r.erase(r.begin() + row);
    cases.push_back({fmt::format("row {} removed", row + 1), file(header, r), ""});
    r = rows;
    r.insert(r.begin() + row, rows[row]);
    cases.push_back({fmt::format("row {} duplicated", row + 1), file(header, r), ""});
    r = rows;
    r[row].push_back("0");
    cases.push_back({fmt::format("row {}: a field too many", row + 1), file(header, r), "",
                     static_cast<int>(row) + 2});
    r = rows;
    r[row].pop_back();
    cases.push_back({fmt::format("row {}: a field too few", row + 1), file(header, r), "",
                     static_cast<int>(row) + 2});
  }

  // The file as a whole.
  cases.push_back({"empty file", "", ""});
  cases.push_back({"only a header", join(header) + "\n", ""});
  cases.push_back({"only a comment", "# nothing here\n", ""});
  cases.push_back({"only blank lines", "\n\n  \n", ""});
  cases.push_back({"byte-order mark", "\xEF\xBB\xBF" + good, ""});
  std::string crlf;
  for (const char ch : good)
    crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
  cases.push_back({"CRLF line ends", crlf, ""});
  cases.push_back({"no final line break", good.substr(0, good.size() - 1), ""});
  cases.push_back(
      {"a NUL byte in the first row",
       join(header) + "\n" + std::string(1, '\0') + good.substr(join(header).size() + 1), "", 2});
  for (std::size_t cut = 1; cut < good.size(); ++cut)
    if (good[cut - 1] == '\n' || good[cut] == ',')
      cases.push_back({fmt::format("cut after byte {}", cut), good.substr(0, cut), ""});
  return cases;
}

}  // namespace cryodrill::test

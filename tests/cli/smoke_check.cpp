// icetraj_smoke_check OUT_DIR EXPECT_FILE: checks an icetraj-batch output folder (summary.json,
// samples.csv, other files) against the expected outcome of a smoke case (cases/smoke/*.expect).
// Standard library only (no JSON or CSV dependency), so that the tests need nothing extra.
//
// Always checked, whatever the .expect file says:
//   - summary.json is valid JSON and samples.csv has a header starting with `sample`;
//   - every row of samples.csv has as many fields as the header and rows are numbered 0, 1, ...;
//   - summary.json "samples" equals the number of rows, its "counts" equal the status column's
//     counts, and each target's "hits" equal the sum of its 0/1 column.
//
// The .expect file: one check per line; `#` starts a comment; blank lines are ignored.
//   rows N                            samples.csv has N data rows
//   summary PATH OP ...               a value of summary.json, PATH like counts.crossed,
//                                     targets[0].probability, case.fragment.length
//   sample ROW COLUMN OP ...          one field of samples.csv (ROW from 0, COLUMN by header name)
//   column COLUMN OP ...              every field of a column
//   count COLUMN VALUE OP ...         the number of rows whose COLUMN equals VALUE
//   file RELPATH                      OUT_DIR/RELPATH exists and is not empty
//   nofile RELPATH                    OUT_DIR/RELPATH does not exist
// where OP is one of
//   = VALUE                           equal: as numbers when both are numbers, else as text
//   ~ VALUE TOL                       |x - VALUE| <= TOL (numbers)
//   in LO HI                          LO <= x <= HI (numbers)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// ------------------------------------------------------------------------------------------
// A minimal JSON reader (RFC 8259 subset: enough for summary.json)
// ------------------------------------------------------------------------------------------

struct Json {
  enum Kind { Null, Bool, Number, String, Array, Object } kind = Null;
  bool b = false;
  double num = 0;
  std::string text;  // String: the value; Number: as written
  std::vector<Json> items;
  std::vector<std::pair<std::string, Json>> members;

  const Json* member(const std::string& k) const {
    for (const auto& [name, v] : members)
      if (name == k) return &v;
    return nullptr;
  }
  std::string str() const {
    switch (kind) {
      case Null: return "null";
      case Bool: return b ? "true" : "false";
      case Number: return text;
      case String: return text;
      case Array: return "<array of " + std::to_string(items.size()) + ">";
      case Object: return "<object>";
    }
    return "?";
  }
};

class JsonParser {
 public:
  explicit JsonParser(const std::string& s) : s_(s) {}
  Json parseDocument() {
    Json v = value();
    ws();
    if (p_ != s_.size()) error("trailing characters");
    return v;
  }

 private:
  [[noreturn]] void error(const std::string& what) const {
    throw std::runtime_error("summary.json: " + what + " at byte " + std::to_string(p_));
  }
  void ws() {
    while (p_ < s_.size() && (s_[p_] == ' ' || s_[p_] == '\n' || s_[p_] == '\r' || s_[p_] == '\t')) ++p_;
  }
  bool lit(const char* w) {
    const std::string t(w);
    if (s_.compare(p_, t.size(), t) == 0) {
      p_ += t.size();
      return true;
    }
    return false;
  }
  Json value() {
    ws();
    if (p_ >= s_.size()) error("unexpected end");
    Json v;
    const char c = s_[p_];
    if (c == '{') {
      v.kind = Json::Object;
      ++p_;
      ws();
      if (p_ < s_.size() && s_[p_] == '}') {
        ++p_;
        return v;
      }
      for (;;) {
        ws();
        if (p_ >= s_.size() || s_[p_] != '"') error("expected a key");
        std::string k = string();
        ws();
        if (p_ >= s_.size() || s_[p_] != ':') error("expected ':'");
        ++p_;
        v.members.emplace_back(std::move(k), value());
        ws();
        if (p_ < s_.size() && s_[p_] == ',') {
          ++p_;
          continue;
        }
        if (p_ < s_.size() && s_[p_] == '}') {
          ++p_;
          return v;
        }
        error("expected ',' or '}'");
      }
    }
    if (c == '[') {
      v.kind = Json::Array;
      ++p_;
      ws();
      if (p_ < s_.size() && s_[p_] == ']') {
        ++p_;
        return v;
      }
      for (;;) {
        v.items.push_back(value());
        ws();
        if (p_ < s_.size() && s_[p_] == ',') {
          ++p_;
          continue;
        }
        if (p_ < s_.size() && s_[p_] == ']') {
          ++p_;
          return v;
        }
        error("expected ',' or ']'");
      }
    }
    if (c == '"') {
      v.kind = Json::String;
      v.text = string();
      return v;
    }
    if (lit("true")) {
      v.kind = Json::Bool;
      v.b = true;
      return v;
    }
    if (lit("false")) {
      v.kind = Json::Bool;
      return v;
    }
    if (lit("null")) return v;
    const std::size_t start = p_;
    while (p_ < s_.size() && std::string("+-0123456789.eE").find(s_[p_]) != std::string::npos) ++p_;
    if (p_ == start) error(std::string("unexpected '") + c + "'");
    v.kind = Json::Number;
    v.text = s_.substr(start, p_ - start);
    char* end = nullptr;
    v.num = std::strtod(v.text.c_str(), &end);
    if (end != v.text.c_str() + v.text.size()) error("bad number \"" + v.text + "\"");
    return v;
  }
  std::string string() {
    ++p_;  // opening quote
    std::string out;
    while (p_ < s_.size() && s_[p_] != '"') {
      char ch = s_[p_++];
      if (ch == '\\') {
        if (p_ >= s_.size()) error("bad escape");
        const char e = s_[p_++];
        switch (e) {
          case 'n': ch = '\n'; break;
          case 't': ch = '\t'; break;
          case 'r': ch = '\r'; break;
          case 'b': ch = '\b'; break;
          case 'f': ch = '\f'; break;
          case 'u':  // keep \uXXXX as written: summary.json only uses it for control characters
            out += "\\u";
            continue;
          default: ch = e;
        }
      }
      out += ch;
    }
    if (p_ >= s_.size()) error("unterminated string");
    ++p_;
    return out;
  }
  const std::string& s_;
  std::size_t p_ = 0;
};

/// Looks up "a.b[2].c" in a JSON value; nullptr when absent.
const Json* lookup(const Json& root, const std::string& path) {
  const Json* cur = &root;
  std::size_t i = 0;
  while (i < path.size() && cur) {
    if (path[i] == '.') {
      ++i;
      continue;
    }
    if (path[i] == '[') {
      const std::size_t e = path.find(']', i);
      if (e == std::string::npos) return nullptr;
      const std::size_t k = std::stoul(path.substr(i + 1, e - i - 1));
      if (cur->kind != Json::Array || k >= cur->items.size()) return nullptr;
      cur = &cur->items[k];
      i = e + 1;
      continue;
    }
    const std::size_t e = path.find_first_of(".[", i);
    const std::string key = path.substr(i, e == std::string::npos ? std::string::npos : e - i);
    if (cur->kind != Json::Object) return nullptr;
    cur = cur->member(key);
    i = e == std::string::npos ? path.size() : e;
  }
  return cur;
}

// ------------------------------------------------------------------------------------------
// CSV (RFC 4180 quoting)
// ------------------------------------------------------------------------------------------

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  return out;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + p.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Csv readCsv(const fs::path& p) {
  std::istringstream in(slurp(p));
  Csv csv;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(p.string() + " is empty");
  csv.header = splitCsvLine(line);
  while (std::getline(in, line)) csv.rows.push_back(splitCsvLine(line));
  return csv;
}

// ------------------------------------------------------------------------------------------
// Checks
// ------------------------------------------------------------------------------------------

int g_failures = 0;
int g_checks = 0;

void report(bool ok, const std::string& what) {
  ++g_checks;
  if (!ok) ++g_failures;
  std::cout << (ok ? "  ok    " : "  FAIL  ") << what << "\n";
}

std::optional<double> number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return std::nullopt;
  return v;
}

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// Applies `op args` to the value `got` (as text); returns an empty string when it holds,
/// else what was expected.
std::string compare(const std::string& got, const std::vector<std::string>& op) {
  if (op.empty()) return "missing operator (= VALUE, ~ VALUE TOL or in LO HI)";
  const std::string& o = op[0];
  if (o == "=" && op.size() == 2) {
    const auto a = number(got), b = number(op[1]);
    if (a && b) return *a == *b ? "" : "expected " + op[1];
    return got == op[1] ? "" : "expected \"" + op[1] + "\"";
  }
  if (o == "~" && op.size() == 3) {
    const auto a = number(got), b = number(op[1]), tol = number(op[2]);
    if (!b || !tol) return "bad check: ~ needs two numbers";
    if (!a) return "expected a number near " + op[1];
    const double d = std::abs(*a - *b);
    return d <= *tol ? "" : "expected " + op[1] + " +- " + op[2] + " (off by " + fmt(d) + ")";
  }
  if (o == "in" && op.size() == 3) {
    const auto a = number(got), lo = number(op[1]), hi = number(op[2]);
    if (!lo || !hi) return "bad check: in needs two numbers";
    if (!a) return "expected a number in [" + op[1] + ", " + op[2] + "]";
    return (*a >= *lo && *a <= *hi) ? "" : "expected a value in [" + op[1] + ", " + op[2] + "]";
  }
  return "bad check operator \"" + o + "\" (use = VALUE, ~ VALUE TOL or in LO HI)";
}

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> w;
  std::istringstream in(line);
  std::string t;
  while (in >> t) w.push_back(t);
  return w;
}

std::string joinWords(const std::vector<std::string>& w, std::size_t from) {
  std::string s;
  for (std::size_t i = from; i < w.size(); ++i) s += (i > from ? " " : "") + w[i];
  return s;
}

void builtinChecks(const Json& summary, const Csv& csv) {
  report(!csv.header.empty() && csv.header[0] == "sample", "samples.csv header starts with \"sample\"");
  bool shape_ok = true, numbering_ok = true;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    if (csv.rows[r].size() != csv.header.size()) shape_ok = false;
    if (csv.rows[r].empty() || csv.rows[r][0] != std::to_string(r)) numbering_ok = false;
  }
  report(shape_ok, "every samples.csv row has " + std::to_string(csv.header.size()) + " fields");
  report(numbering_ok, "samples.csv rows are numbered 0.." + std::to_string(csv.rows.size()) + "-1 in order");
  const Json* n = lookup(summary, "samples");
  report(n && n->kind == Json::Number && n->num == static_cast<double>(csv.rows.size()),
         "summary.json samples (" + (n ? n->str() : "absent") + ") = samples.csv rows (" +
             std::to_string(csv.rows.size()) + ")");
  const int status_col = csv.column("status");
  report(status_col >= 0, "samples.csv has a status column");
  if (const Json* counts = lookup(summary, "counts"); counts && status_col >= 0) {
    for (const auto& [status, v] : counts->members) {
      long long k = 0;
      for (const auto& row : csv.rows)
        if (static_cast<int>(row.size()) > status_col && row[status_col] == status) ++k;
      report(v.kind == Json::Number && v.num == static_cast<double>(k),
             "summary.json counts." + status + " (" + v.str() + ") = samples.csv rows with that status (" +
                 std::to_string(k) + ")");
    }
  } else {
    report(false, "summary.json has counts");
  }
  if (const Json* targets = lookup(summary, "targets"); targets && targets->kind == Json::Array) {
    for (const Json& t : targets->items) {
      const Json* name = t.member("name");
      const Json* hits = t.member("hits");
      const int col = name ? csv.column(name->text) : -1;
      if (col < 0 || !hits) {
        report(false, "target " + (name ? name->text : "?") + " has a samples.csv column and hits");
        continue;
      }
      long long k = 0;
      for (const auto& row : csv.rows)
        if (static_cast<int>(row.size()) > col && row[col] == "1") ++k;
      report(hits->num == static_cast<double>(k), "summary.json target " + name->text + " hits (" + hits->str() +
                                                      ") = ones in its samples.csv column (" + std::to_string(k) + ")");
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: icetraj_smoke_check OUT_DIR EXPECT_FILE\n";
    return 2;
  }
  const fs::path out(argv[1]);
  const fs::path expect(argv[2]);
  try {
    std::cout << "checking " << out.string() << " against " << expect.string() << "\n";
    const Json summary = JsonParser(slurp(out / "summary.json")).parseDocument();
    const Csv csv = readCsv(out / "samples.csv");
    builtinChecks(summary, csv);

    std::istringstream lines(slurp(expect));
    std::string line;
    int lineno = 0;
    while (std::getline(lines, line)) {
      ++lineno;
      if (const auto h = line.find('#'); h != std::string::npos) line.erase(h);
      const std::vector<std::string> w = words(line);
      if (w.empty()) continue;
      const std::string where = expect.filename().string() + ":" + std::to_string(lineno) + ": ";
      const std::string& kind = w[0];
      if (kind == "rows" && w.size() == 2) {
        report(std::to_string(csv.rows.size()) == w[1],
               where + "samples.csv has " + w[1] + " rows (got " + std::to_string(csv.rows.size()) + ")");
      } else if (kind == "summary" && w.size() >= 3) {
        const Json* v = lookup(summary, w[1]);
        const std::vector<std::string> op(w.begin() + 2, w.end());
        const std::string got = v ? v->str() : "<absent>";
        const std::string why = v ? compare(got, op) : "absent";
        report(why.empty(), where + "summary " + w[1] + " " + joinWords(w, 2) + " (got " + got + ")" +
                                (why.empty() ? "" : ": " + why));
      } else if (kind == "sample" && w.size() >= 4) {
        const auto row = number(w[1]);
        const int col = csv.column(w[2]);
        const std::vector<std::string> op(w.begin() + 3, w.end());
        if (!row || *row < 0 || *row >= static_cast<double>(csv.rows.size()) || col < 0) {
          report(false, where + "sample " + w[1] + " " + w[2] + ": no such row or column");
          continue;
        }
        const std::string got = csv.rows[static_cast<std::size_t>(*row)][static_cast<std::size_t>(col)];
        const std::string why = compare(got, op);
        report(why.empty(), where + "sample " + w[1] + " " + w[2] + " " + joinWords(w, 3) + " (got " + got + ")" +
                                (why.empty() ? "" : ": " + why));
      } else if (kind == "column" && w.size() >= 3) {
        const int col = csv.column(w[1]);
        const std::vector<std::string> op(w.begin() + 2, w.end());
        if (col < 0) {
          report(false, where + "column " + w[1] + ": no such column");
          continue;
        }
        std::string first_bad;
        for (std::size_t r = 0; r < csv.rows.size() && first_bad.empty(); ++r) {
          const std::string why = compare(csv.rows[r][static_cast<std::size_t>(col)], op);
          if (!why.empty())
            first_bad = "row " + std::to_string(r) + " has " + csv.rows[r][static_cast<std::size_t>(col)] + ": " + why;
        }
        report(first_bad.empty() && !csv.rows.empty(), where + "column " + w[1] + " " + joinWords(w, 2) + " in every row" +
                                                           (first_bad.empty() ? "" : " (" + first_bad + ")"));
      } else if (kind == "count" && w.size() >= 4) {
        const int col = csv.column(w[1]);
        if (col < 0) {
          report(false, where + "count " + w[1] + ": no such column");
          continue;
        }
        long long k = 0;
        for (const auto& row : csv.rows)
          if (row[static_cast<std::size_t>(col)] == w[2]) ++k;
        const std::vector<std::string> op(w.begin() + 3, w.end());
        const std::string why = compare(std::to_string(k), op);
        report(why.empty(), where + "count of " + w[1] + " = " + w[2] + " " + joinWords(w, 3) + " (got " +
                                std::to_string(k) + ")" + (why.empty() ? "" : ": " + why));
      } else if (kind == "file" && w.size() == 2) {
        std::error_code ec;
        const bool ok = fs::is_regular_file(out / w[1], ec) && fs::file_size(out / w[1], ec) > 0;
        report(ok, where + "file " + w[1] + " exists and is not empty");
      } else if (kind == "nofile" && w.size() == 2) {
        std::error_code ec;
        report(!fs::exists(out / w[1], ec), where + "no file " + w[1]);
      } else {
        report(false, where + "cannot read this check: " + line);
      }
    }
  } catch (const std::exception& e) {
    std::cout << "  FAIL  " << e.what() << "\n";
    return 1;
  }
  std::cout << (g_failures ? "FAILED: " : "passed: ") << g_checks - g_failures << " of " << g_checks
            << " checks hold\n";
  return g_failures ? 1 : 0;
}

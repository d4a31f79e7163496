#include "io/outputs/samples_csv.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <system_error>
#include <utility>

#include "io/common/csv.hpp"
#include "io/common/files.hpp"
#include "io/common/number_text.hpp"
#include "io/results/criteria_eval.hpp"
#include "io/results/tally.hpp"
#include "kernel/error.hpp"

namespace icetraj::io {

namespace fs = std::filesystem;

namespace {

// Reasons go in one CSV line: line breaks would split the row (and break --resume's row count).
std::string oneLine(std::string_view s) {
  std::string r(s);
  for (char& ch : r)
    if (ch == '\n' || ch == '\r') ch = ' ';
  return r;
}

std::string readWholeFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open for reading");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

double parseDouble(const std::string& s, const fs::path& path, std::int64_t line, const std::string& col) {
  const char* b = s.c_str();
  char* e = nullptr;
  const double v = std::strtod(b, &e);
  if (e == b || *e != '\0')
    throw Error(path.string() + ":" + std::to_string(line) + ": column " + col + ": expected a number, got \"" + s +
                "\"");
  return v;
}

kernel::Status parseStatus(const std::string& s, const fs::path& path, std::int64_t line) {
  for (int i = 0; i < CampaignTally::kStatusCount; ++i) {
    const auto st = static_cast<kernel::Status>(i);
    if (kernel::toString(st) == s) return st;
  }
  throw Error(path.string() + ":" + std::to_string(line) + ": unknown status \"" + s + "\"");
}

std::vector<std::string> variedKeys(const Case& c) {
  std::vector<std::string> k;
  if (c.monte_carlo)
    for (const auto& v : c.monte_carlo->vary) k.push_back(v.key);
  return k;
}

/// A 0/1 field of a row (a target's or a criterion's column).
std::uint8_t parseFlag(const std::string& h, const fs::path& path, std::int64_t line_no, const std::string& col) {
  if (h != "0" && h != "1")
    throw Error(path.string() + ":" + std::to_string(line_no) + ": column " + col + ": expected 0 or 1, got \"" + h +
                "\"");
  return h == "1" ? 1 : 0;
}

std::vector<std::string> targetNames(const Case& c) {
  std::vector<std::string> k;
  for (const auto& t : c.targets) k.push_back(t.name);
  return k;
}

/// One row of samples.csv from its fields (line_no for the messages).
SampleResult parseRow(const std::vector<std::string>& f, const fs::path& path, std::int64_t line_no,
                      const std::vector<std::string>& varied_keys, const std::vector<std::string>& target_names,
                      const std::vector<std::string>& criterion_columns,
                      const std::vector<std::string>& region_columns) {
  SampleResult r;
  std::size_t i = 0;
  r.sample = static_cast<std::int64_t>(parseDouble(f[i++], path, line_no, "sample"));
  for (const std::string& key : varied_keys) r.varied.push_back(parseDouble(f[i++], path, line_no, key));
  r.status = parseStatus(f[i++], path, line_no);
  auto num = [&](const char* col) { return parseDouble(f[i++], path, line_no, col); };
  r.t = num("t");
  r.position = {num("x"), num("y"), num("z")};
  r.velocity = {num("u"), num("v"), num("w")};
  r.speed_rel = num("speed_rel");
  r.kinetic_energy = num("kinetic_energy");
  r.mass = num("mass");
  for (const std::string& target : target_names) r.hits.push_back(parseFlag(f[i++], path, line_no, target));
  for (const std::string& col : criterion_columns) r.criteria.push_back(parseFlag(f[i++], path, line_no, col));
  for (const std::string& col : region_columns) r.release.push_back(parseDouble(f[i++], path, line_no, col));
  r.reason = f[i++];
  return r;
}

/// The header line with the extra columns after `reason`.
std::string headerWith(const std::string& header, const std::vector<std::string>& extra_columns) {
  std::string h = header;
  for (const std::string& c : extra_columns) h += ',' + csvField(c);
  return h;
}

}  // namespace

std::vector<std::string> SamplesCsvWriter::columns(const std::vector<std::string>& varied_keys,
                                                   const std::vector<std::string>& target_names,
                                                   const std::vector<std::string>& criterion_columns,
                                                   const std::vector<std::string>& region_columns) {
  std::vector<std::string> c{"sample"};
  c.insert(c.end(), varied_keys.begin(), varied_keys.end());
  for (const char* k : {"status", "t", "x", "y", "z", "u", "v", "w", "speed_rel", "kinetic_energy", "mass"})
    c.emplace_back(k);
  c.insert(c.end(), target_names.begin(), target_names.end());
  c.insert(c.end(), criterion_columns.begin(), criterion_columns.end());
  c.insert(c.end(), region_columns.begin(), region_columns.end());
  c.emplace_back("reason");
  return c;
}

std::string samplesCsvHeader(const std::vector<std::string>& varied_keys, const std::vector<std::string>& target_names,
                             const std::vector<std::string>& criterion_columns,
                             const std::vector<std::string>& region_columns) {
  std::string h;
  bool first = true;
  for (const auto& c : SamplesCsvWriter::columns(varied_keys, target_names, criterion_columns, region_columns)) {
    if (!first) h += ',';
    first = false;
    h += csvField(c);
  }
  return h;
}

std::string samplesCsvRow(const SampleResult& r) {
  std::string s = std::to_string(r.sample);
  for (double v : r.varied) {
    s += ',';
    appendDouble(s, v);
  }
  s += ',';
  s += kernel::toString(r.status);
  for (double v : {r.t, r.position[0], r.position[1], r.position[2], r.velocity[0], r.velocity[1], r.velocity[2],
                   r.speed_rel, r.kinetic_energy, r.mass}) {
    s += ',';
    appendDouble(s, v);
  }
  for (auto h : r.hits) s += h ? ",1" : ",0";
  for (auto h : r.criteria) s += h ? ",1" : ",0";
  for (double v : r.release) {
    s += ',';
    appendDouble(s, v);
  }
  s += ',';
  s += csvField(oneLine(r.reason));
  return s;
}

SamplesCsvWriter::SamplesCsvWriter(const fs::path& path, std::vector<std::string> varied_keys,
                                   std::vector<std::string> target_names, Mode mode,
                                   std::vector<std::string> criterion_columns, std::vector<std::string> region_columns,
                                   std::vector<std::string> extra_columns)
    : path_(path),
      varied_keys_(std::move(varied_keys)),
      target_names_(std::move(target_names)),
      criterion_columns_(std::move(criterion_columns)),
      region_columns_(std::move(region_columns)),
      extra_columns_(std::move(extra_columns)) {
  if (path_.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(path_.parent_path(), ec);
    if (ec) throw WriteError(path_.string() + ": cannot create its folder: " + ec.message());
  }
  const std::string header =
      headerWith(samplesCsvHeader(varied_keys_, target_names_, criterion_columns_, region_columns_), extra_columns_);
  if (mode == Mode::Resume && fs::exists(path_)) keepRowsOf(readWholeFile(path_), header);
  open(bytes_ == 0, header);
}

void SamplesCsvWriter::keepRowsOf(const std::string& text, const std::string& header) {
  const std::size_t first_nl = text.find('\n');
  if (first_nl == std::string::npos) return;  // no complete header: a new file
  if (std::string_view(text).substr(0, first_nl) != header)
    throw Error(path_.string() + ": cannot resume: its header differs from the case's columns (" + header + ")");
  // Cut off a row that an interruption left without its newline.
  const std::size_t last_nl = text.rfind('\n');
  if (last_nl + 1 != text.size()) {
    std::error_code ec;
    fs::resize_file(path_, last_nl + 1, ec);
    if (ec) throw WriteError(path_.string() + ": cannot cut off its incomplete last row: " + ec.message());
  }
  for (std::size_t i = first_nl + 1; i <= last_nl; ++i)
    if (text[i] == '\n') ++rows_;
  bytes_ = static_cast<std::int64_t>(last_nl + 1);
  digest_ = fnv1a(std::string_view(text).substr(0, last_nl + 1));
}

void SamplesCsvWriter::open(bool new_file, const std::string& header) {
  // O_APPEND: a failed write is cut back with ftruncate, and the next one lands after it.
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (new_file ? O_TRUNC : 0), 0666);
  if (fd_ < 0) throw WriteError(path_.string() + ": cannot open for writing: " + errnoText());
  try {
    if (new_file) {
      append(header + "\n");
      // A new file: its folder's entry synced too, so that a crash of the machine cannot lose the
      // file itself (its rows are synced as they are written, see write()).
      syncFolder(path_.has_parent_path() ? path_.parent_path() : fs::path("."));
    }
    sync();  // the header, or the kept rows, on the disk: what synced() says from the start
  } catch (...) {  // (no destructor runs for a constructor that throws)
    ::close(std::exchange(fd_, -1));
    throw;
  }
}

SamplesCsvWriter::SamplesCsvWriter(const Case& c, Mode mode, std::vector<std::string> extra_columns)
    : SamplesCsvWriter(fs::path(c.output.dir) / "samples.csv", variedKeys(c), targetNames(c), mode,
                       criterionColumnNames(c.targets), regionColumnNames(c.release.region), std::move(extra_columns)) {}

SamplesCsvWriter::~SamplesCsvWriter() {
  if (fd_ >= 0) ::close(fd_);
}

SamplesCsvWriter::SamplesCsvWriter(SamplesCsvWriter&& o) noexcept
    : path_(std::move(o.path_)),
      varied_keys_(std::move(o.varied_keys_)),
      target_names_(std::move(o.target_names_)),
      criterion_columns_(std::move(o.criterion_columns_)),
      region_columns_(std::move(o.region_columns_)),
      extra_columns_(std::move(o.extra_columns_)),
      fd_(std::exchange(o.fd_, -1)),
      rows_(o.rows_),
      bytes_(o.bytes_),
      digest_(o.digest_),
      synced_(o.synced_),
      last_sync_(o.last_sync_) {}

SamplesCsvWriter& SamplesCsvWriter::operator=(SamplesCsvWriter&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(o.path_);
    varied_keys_ = std::move(o.varied_keys_);
    target_names_ = std::move(o.target_names_);
    criterion_columns_ = std::move(o.criterion_columns_);
    region_columns_ = std::move(o.region_columns_);
    extra_columns_ = std::move(o.extra_columns_);
    fd_ = std::exchange(o.fd_, -1);
    rows_ = o.rows_;
    bytes_ = o.bytes_;
    digest_ = o.digest_;
    synced_ = o.synced_;
    last_sync_ = o.last_sync_;
  }
  return *this;
}

void SamplesCsvWriter::write(std::span<const SampleResult> chunk, std::span<const std::string> extra_fields) {
  if (fd_ < 0) throw Error(path_.string() + ": write after close");
  if (extra_fields.size() != (extra_columns_.empty() ? 0 : chunk.size()))
    throw Error(path_.string() + ": " + std::to_string(extra_fields.size()) + " rows of extra fields for " +
                std::to_string(chunk.size()) + " rows and " + std::to_string(extra_columns_.size()) + " extra columns");
  std::string text;
  std::int64_t next = rows_;
  for (const auto& r : chunk) {
    if (r.sample != next)
      throw Error(path_.string() + ": samples must be written in order: expected sample " + std::to_string(next) +
                  ", got " + std::to_string(r.sample));
    if (r.varied.size() != varied_keys_.size() || r.hits.size() != target_names_.size() ||
        r.criteria.size() != criterion_columns_.size() || r.release.size() != region_columns_.size())
      throw Error(path_.string() + ": sample " + std::to_string(r.sample) + " has " + std::to_string(r.varied.size()) +
                  " varied values, " + std::to_string(r.hits.size()) + " target flags, " +
                  std::to_string(r.criteria.size()) + " criterion flags and " + std::to_string(r.release.size()) +
                  " release values; the file has " + std::to_string(varied_keys_.size()) + ", " +
                  std::to_string(target_names_.size()) + ", " + std::to_string(criterion_columns_.size()) + " and " +
                  std::to_string(region_columns_.size()));
    text += samplesCsvRow(r);
    if (!extra_fields.empty()) text += extra_fields[static_cast<std::size_t>(next - rows_)];
    text += '\n';
    ++next;
  }
  append(text);
  rows_ = next;
  if (std::chrono::duration<double>(std::chrono::steady_clock::now() - last_sync_).count() >= kSyncSeconds) sync();
}

std::string SamplesCsvWriter::syncedMismatch(const fs::path& path, const Synced& s) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (ec || !in) return "it cannot be read";
  if (s.bytes < 0 || size < static_cast<std::uintmax_t>(s.bytes))
    return "it holds " + std::to_string(size) + " bytes of those " + std::to_string(s.bytes);
  // (in pieces: the file may be large, and s.bytes comes from a file too)
  std::vector<char> buf(std::size_t(1) << 20);
  std::uint64_t d = fnv1a({});
  for (std::int64_t left = s.bytes; left > 0;) {
    const auto n = static_cast<std::streamsize>(std::min<std::int64_t>(left, std::int64_t(buf.size())));
    if (!in.read(buf.data(), n)) return "it cannot be read";
    d = fnv1a(std::string_view(buf.data(), static_cast<std::size_t>(n)), d);
    left -= n;
  }
  return d == s.digest ? "" : "its first " + std::to_string(s.bytes) + " bytes differ";
}

void SamplesCsvWriter::append(std::string_view text) {
  if (!writeAll(fd_, text)) {
    const std::string why = errnoText();
    // The part of the chunk that reached the file goes again (best effort: a full disk still
    // lets a file shrink), so that the file ends with the last complete chunk, as rows() says.
    [[maybe_unused]] const int cut = ::ftruncate(fd_, static_cast<off_t>(bytes_));
    throw WriteError(path_.string() + ": cannot write: " + why + " (it keeps its first " + std::to_string(rows_) +
                     " rows)");
  }
  bytes_ += static_cast<std::int64_t>(text.size());
  digest_ = fnv1a(text, digest_);
}

void SamplesCsvWriter::sync() {
  if (fd_ < 0) return;
  if (::fdatasync(fd_) != 0) throw WriteError(path_.string() + ": cannot sync to the disk: " + errnoText());
  synced_ = {rows_, bytes_, digest_};
  last_sync_ = std::chrono::steady_clock::now();
}

void SamplesCsvWriter::close() {
  if (fd_ < 0) return;
  const bool synced = ::fdatasync(fd_) == 0;
  const std::string why = synced ? std::string() : errnoText();
  const bool closed = ::close(std::exchange(fd_, -1)) == 0;
  if (!synced || !closed)
    throw WriteError(path_.string() + ": cannot sync to the disk and close: " + (why.empty() ? errnoText() : why));
  synced_ = {rows_, bytes_, digest_};
}

std::vector<SampleResult> readSamplesCsv(const fs::path& path, const std::vector<std::string>& varied_keys,
                                         const std::vector<std::string>& target_names,
                                         const std::vector<std::string>& criterion_columns,
                                         const std::vector<std::string>& region_columns,
                                         const std::vector<std::string>& extra_columns,
                                         std::vector<std::vector<std::string>>* extra_fields) {
  const std::string text = readWholeFile(path);
  const std::string header =
      headerWith(samplesCsvHeader(varied_keys, target_names, criterion_columns, region_columns), extra_columns);
  std::vector<SampleResult> out;
  std::size_t pos = text.find('\n');
  if (pos == std::string::npos) return out;  // no complete header: nothing kept
  if (std::string_view(text).substr(0, pos) != header)
    throw Error(path.string() + ": header differs from the case's columns (" + header + ")");
  const std::size_t ncol = 1 + varied_keys.size() + 11 + target_names.size() + criterion_columns.size() +
                           region_columns.size() + 1 + extra_columns.size();
  std::int64_t line_no = 1;
  std::vector<std::string> f;
  for (++pos; pos < text.size();) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // incomplete last row
    ++line_no;
    splitCsvLine(std::string_view(text).substr(pos, nl - pos), f);
    pos = nl + 1;
    if (f.size() != ncol)
      throw Error(path.string() + ":" + std::to_string(line_no) + ": expected " + std::to_string(ncol) +
                  " columns, got " + std::to_string(f.size()));
    SampleResult r = parseRow(f, path, line_no, varied_keys, target_names, criterion_columns, region_columns);
    if (r.sample != static_cast<std::int64_t>(out.size()))
      throw Error(path.string() + ":" + std::to_string(line_no) + ": expected sample " + std::to_string(out.size()) +
                  ", got " + std::to_string(r.sample));
    out.push_back(std::move(r));
    if (extra_fields) extra_fields->emplace_back(f.end() - static_cast<std::ptrdiff_t>(extra_columns.size()), f.end());
  }
  return out;
}

}  // namespace icetraj::io

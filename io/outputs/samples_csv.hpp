#pragma once
// samples.csv (docs/case_files.md "Outputs"): one row per sample in sample order, written in
// chunks while a campaign runs and read back by --resume.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/case/case.hpp"
#include "io/common/hash.hpp"
#include "io/results/results.hpp"

namespace icetraj::io {

/**
 * samples.csv, written in sample order in chunks during a run so that an interrupted run keeps
 * every sample it finished. Columns: `sample`, each varied key by its key path, then
 * `status,t,x,y,z,u,v,w,speed_rel,kinetic_energy,mass`, one 0/1 column per target name, one 0/1
 * column per (target, criterion) pair named `<target>.<criterion>` (hit and criterion; only when
 * some target has criteria), the release region's columns when the case has one (x0, y0, z0[,
 * face]: regionColumnNames), then `reason` (the failure reason; empty unless status is failed).
 *
 * A file may carry further columns after `reason` (extra_columns: subset simulation's level,
 * chain, step and limit_state), whose fields each row's write gives as text.
 *
 * @warning Mode::Truncate starts a new file. Mode::Resume keeps the rows already there (after
 *   checking the header, and cutting off a last row that an interruption left incomplete) and
 *   appends from sample rows(); read the kept rows back with readSamplesCsv.
 */
class SamplesCsvWriter {
 public:
  enum class Mode { Truncate, Resume };

  /// @param criterion_columns the (target, criterion) columns (criterionColumnNames), in the
  ///   order of SampleResult::criteria; @param region_columns regionColumnNames (SampleResult::release);
  ///   @param extra_columns further columns after `reason`.
  SamplesCsvWriter(const std::filesystem::path& path, std::vector<std::string> varied_keys,
                   std::vector<std::string> target_names, Mode mode = Mode::Truncate,
                   std::vector<std::string> criterion_columns = {}, std::vector<std::string> region_columns = {},
                   std::vector<std::string> extra_columns = {});
  /// output.dir/samples.csv for a case: its monte_carlo.vary keys and target names (and extra_columns).
  explicit SamplesCsvWriter(const Case& c, Mode mode = Mode::Truncate, std::vector<std::string> extra_columns = {});
  ~SamplesCsvWriter();
  SamplesCsvWriter(const SamplesCsvWriter&) = delete;
  SamplesCsvWriter& operator=(const SamplesCsvWriter&) = delete;
  SamplesCsvWriter(SamplesCsvWriter&& o) noexcept;
  SamplesCsvWriter& operator=(SamplesCsvWriter&& o) noexcept;

  /// Appends one chunk of consecutive samples (r.sample must equal rows(), rows()+1, ...) with
  /// one write (the rows survive the process being killed), and at most every kSyncSeconds
  /// syncs the file to the disk (they survive a crash of the machine, or its power, too; close()
  /// syncs as well). Throws icetraj::Error for a row of the wrong shape, WriteError naming the
  /// file when the disk refuses the rows (full, a size limit): the file is then cut back to the
  /// rows before the chunk, and rows() and synced() still say what it holds. With extra columns,
  /// extra_fields[k] is row k's further fields, each after its comma (",3,1,0.25"); else empty.
  void write(std::span<const SampleResult> chunk, std::span<const std::string> extra_fields = {});
  void write(const SampleResult& r) { write(std::span<const SampleResult>(&r, 1)); }
  static constexpr double kSyncSeconds = 10;
  /// Syncs the rows written so far to the disk now (WriteError when the disk refuses).
  void sync();
  /// Syncs and closes (the destructor closes too, without throwing).
  void close();

  /// Rows in the file: the next sample number to write.
  std::int64_t rows() const { return rows_; }
  /// What the last sync put on the disk: its rows, its bytes (header included) and their
  /// fnv1a(). checkpoint.json records it, so that --resume can tell the rows it keeps are the ones
  /// this campaign wrote (a crash of the machine keeps at least these bytes).
  struct Synced {
    std::int64_t rows = 0, bytes = 0;
    std::uint64_t digest = 0;
  };
  const Synced& synced() const { return synced_; }
  /// Why the file at path does not begin with the bytes a sync recorded (s.bytes of them, whose
  /// digest is s.digest): "" when it does, else what differs (unreadable, shorter, other bytes).
  static std::string syncedMismatch(const std::filesystem::path& path, const Synced& s);
  const std::filesystem::path& path() const { return path_; }
  /// The header line's column names.
  static std::vector<std::string> columns(const std::vector<std::string>& varied_keys,
                                          const std::vector<std::string>& target_names,
                                          const std::vector<std::string>& criterion_columns = {},
                                          const std::vector<std::string>& region_columns = {});

 private:
  std::filesystem::path path_;
  std::vector<std::string> varied_keys_, target_names_, criterion_columns_, region_columns_, extra_columns_;
  int fd_ = -1;  // opened for appending; no user-space buffer: what write() returned is in the file
  std::int64_t rows_ = 0, bytes_ = 0;
  std::uint64_t digest_ = fnv1a({});
  Synced synced_{0, 0, fnv1a({})};
  std::chrono::steady_clock::time_point last_sync_ = std::chrono::steady_clock::now();
  void keepRowsOf(const std::string& text, const std::string& header);  // Mode::Resume
  void open(bool new_file, const std::string& header);
  void append(std::string_view text);  // the digest following; cut back to bytes_ on a failure
};

/// The header line of samples.csv (no newline).
std::string samplesCsvHeader(const std::vector<std::string>& varied_keys, const std::vector<std::string>& target_names,
                             const std::vector<std::string>& criterion_columns = {},
                             const std::vector<std::string>& region_columns = {});
/// One row of samples.csv (no newline).
std::string samplesCsvRow(const SampleResult& r);

/**
 * Reads the complete rows of a samples.csv (for --resume), criterion flags included; a last line
 * without its newline is ignored. Throws icetraj::Error when the header differs from the one these keys and targets give.
 * With extra_columns (after `reason`), each row's fields of them go to (*extra_fields)[row].
 */
std::vector<SampleResult> readSamplesCsv(const std::filesystem::path& path, const std::vector<std::string>& varied_keys,
                                         const std::vector<std::string>& target_names,
                                         const std::vector<std::string>& criterion_columns = {},
                                         const std::vector<std::string>& region_columns = {},
                                         const std::vector<std::string>& extra_columns = {},
                                         std::vector<std::vector<std::string>>* extra_fields = nullptr);

}  // namespace icetraj::io

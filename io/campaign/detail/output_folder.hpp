#pragma once
// A campaign's output folder on rank 0 (private to io/campaign/): made and locked for the run,
// emptied of a previous run's outputs or, with --resume, checked and its rows kept; then
// samples.csv and checkpoint.json as the chunks are done.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "io/campaign/detail/checkpoint.hpp"
#include "io/campaign/detail/mpi.hpp"
#include "io/campaign/detail/plan.hpp"
#include "io/outputs/samples_csv.hpp"

namespace icetraj::io::detail {

/// An exclusive flock on <output folder>/.icetraj.lock for as long as it lives: two runs into one
/// folder would interleave their rows in samples.csv and overwrite each other's checkpoint.
class FolderLock {
 public:
  FolderLock() = default;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();
  enum class Result { Locked, Busy, Unwritable };
  /// Locked, Busy (another process holds it) or Unwritable (no lock file can be made there:
  /// errno says why).
  Result lock(const std::filesystem::path& dir);

 private:
  int fd_ = -1;
};

/// Removes what an interrupted atomic write leaves (writeFileAtomic's "<name>.tmp.<pid>") in the
/// output folder and its trajectories/, so that a resumed folder holds what an uninterrupted one does.
void removeStaleTemporaries(const std::filesystem::path& dir);

/// Rank 0's output folder: its lock, samples.csv and the checkpoint that follows it.
class OutputFolder {
 public:
  OutputFolder(const Case& c, const CampaignOptions& opt, const CampaignPlan& plan);
  /// A folder whose samples.csv has further columns after `reason` and as many rows as the run
  /// makes, not plan.n (subset simulation: its levels' trajectories, with their level, chain,
  /// step and limit state). prepare() then resizes samples to the kept rows, and keptExtra()
  /// holds their further fields.
  OutputFolder(const Case& c, const CampaignOptions& opt, const CampaignPlan& plan, std::vector<std::string> extra_columns);

  /// Makes and locks the folder. A fresh run removes the previous run's outputs (refused while
  /// the folder holds an interrupted campaign, unless opt.overwrite) and starts samples.csv; a
  /// resume checks that the folder holds this campaign and reads the rows it keeps into
  /// samples[0, kept). Returns kept. Throws InputError for a folder this run may not use.
  std::int64_t prepare(std::vector<SampleResult>& samples);

  /// Appends consecutive rows to samples.csv (with extra columns, each row's further fields:
  /// SamplesCsvWriter::write).
  void append(std::span<const SampleResult> rows, std::span<const std::string> extra_fields = {}) {
    writer_->write(rows, extra_fields);
  }
  /// The further fields of the rows a resume kept (extra columns only).
  const std::vector<std::vector<std::string>>& keptExtra() const { return kept_extra_; }
  /// checkpoint.json after samples.csv holds samples_done rows (complete: false; finish() says).
  void checkpoint(std::int64_t samples_done, bool stopped_early);
  /// Closes samples.csv (synced): every row is on the disk.
  void closeSamples() { writer_->close(); }
  /// The last checkpoint: every sample done and every output written.
  void finish(std::int64_t samples_done, bool stopped_early);
  const std::filesystem::path& dir() const { return dir_; }

 private:
  bool checkResume();
  std::int64_t keepRows(std::vector<SampleResult>& samples);
  void startOver();
  void writeCheckpoint();
  const Case& case_;
  const CampaignOptions& opt_;
  std::filesystem::path dir_, checkpoint_path_, csv_path_;
  std::string what_;  // the folder as the user named it: --out "x" or output.dir "x"
  FolderLock lock_;   // held to the end of the run
  Checkpoint ck_;
  std::optional<SamplesCsvWriter> writer_;
  std::vector<std::string> extra_columns_;            // none: plan.n rows of the usual columns
  std::vector<std::vector<std::string>> kept_extra_;  // their fields in the kept rows
};

/// Runs prepare (which makes and prepares rank 0's folder and returns the rows a resume kept) where
/// `here` (rank 0, writing outputs); every rank learns how it went and how many rows were kept
/// (returned), and rethrows rank 0's error, so that no rank waits for a rank that gave up.
std::int64_t prepareOnRoot(Comm& comm, bool here, const std::function<std::int64_t()>& prepare);

}  // namespace icetraj::io::detail

#include "io/campaign/detail/output_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdio>
#include <system_error>

#include "io/common/files.hpp"
#include "io/results/criteria_eval.hpp"
#include "kernel/error.hpp"

namespace icetraj::io::detail {

namespace fs = std::filesystem;

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

FolderLock::Result FolderLock::lock(const fs::path& dir) {
  fd_ = ::open((dir / ".icetraj.lock").c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (fd_ < 0) return Result::Unwritable;
  return ::flock(fd_, LOCK_EX | LOCK_NB) == 0 ? Result::Locked : Result::Busy;
}

void removeStaleTemporaries(const fs::path& dir) {
  for (const fs::path& d : {dir, dir / "trajectories"}) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) continue;
    for (const auto& e : fs::directory_iterator(d, ec)) {
      const std::string name = e.path().filename().string();
      const std::size_t k = name.rfind(".tmp.");
      if (k == std::string::npos || k + 5 >= name.size()) continue;
      if (name.find_first_not_of("0123456789", k + 5) != std::string::npos) continue;
      fs::remove(e.path(), ec);
    }
  }
}

OutputFolder::OutputFolder(const Case& c, const CampaignOptions& opt, const CampaignPlan& plan)
    : case_(c), opt_(opt), dir_(c.output.dir), checkpoint_path_(dir_ / "checkpoint.json"),
      csv_path_(dir_ / "samples.csv"),
      what_(opt.out_dir ? "--out \"" + dir_.string() + "\"" : "output.dir \"" + dir_.string() + "\"") {
  ck_.version = ICETRAJ_VERSION;
  ck_.case_hash = campaignHash(c);
  ck_.seed = plan.seed;
  ck_.samples_requested = plan.n;
  ck_.sampling = plan.sampling;
}

OutputFolder::OutputFolder(const Case& c, const CampaignOptions& opt, const CampaignPlan& plan,
                           std::vector<std::string> extra_columns)
    : OutputFolder(c, opt, plan) {
  extra_columns_ = std::move(extra_columns);
}

std::int64_t OutputFolder::prepare(std::vector<SampleResult>& samples) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw InputError(what_ + ": cannot create the output folder: " + ec.message() + " (" + where(case_) + ")");
  if (!fs::is_directory(dir_)) throw InputError(what_ + ": exists and is not a folder (" + where(case_) + ")");
  switch (lock_.lock(dir_)) {
    case FolderLock::Result::Locked: break;
    case FolderLock::Result::Busy:
      throw InputError(what_ + " is in use by another icetraj-batch run (it holds " + (dir_ / ".icetraj.lock").string() +
                       "); give this run another folder (" + where(case_) + ")");
    case FolderLock::Result::Unwritable:  // a read-only folder, or one on a read-only disk
      throw InputError(what_ + ": cannot write in the output folder (" + (dir_ / ".icetraj.lock").string() + ": " +
                       errnoText() + ") (" + where(case_) + ")");
  }
  if (checkResume()) return keepRows(samples);
  startOver();
  return 0;
}

bool OutputFolder::checkResume() {
  if (!opt_.resume) return false;
  if (!fs::exists(checkpoint_path_)) {
    if (fs::exists(csv_path_))
      throw InputError("cannot resume " + dir_.string() + ": it has samples.csv but no checkpoint.json, so nothing "
                       "says which case and seed wrote it; run without --resume to start over");
    if (!opt_.quiet) std::fprintf(stderr, "icetraj: nothing to resume in %s; starting the campaign\n", dir_.c_str());
    return false;
  }
  const Checkpoint old = readCheckpoint(checkpoint_path_);
  checkSameCampaign(old, ck_, dir_);
  const std::string refuse = "cannot resume " + dir_.string() + ": ";
  const std::string over = "; run without --resume to start over";
  // No samples.csv after a checkpoint of 0 samples: the run was stopped before it wrote any.
  if (!fs::exists(csv_path_) && old.samples_done > 0) throw InputError(refuse + csv_path_.string() + " is missing" + over);
  if (!fs::exists(csv_path_)) return false;
  // The rows the checkpoint saw synced must still be the file's first bytes (a crash of the
  // machine keeps them; an edit, a copy over it or a damaged disk does not).
  if (old.synced_bytes >= 0) {
    const std::string why =
        SamplesCsvWriter::syncedMismatch(csv_path_, {old.synced_rows, old.synced_bytes, old.synced_digest});
    if (!why.empty())
      throw InputError(refuse + csv_path_.string() + " no longer begins with the " + std::to_string(old.synced_rows) +
                       " rows this campaign wrote and synced (" + why + ": edited, or damaged?)" + over);
  }
  return true;
}

std::int64_t OutputFolder::keepRows(std::vector<SampleResult>& samples) {
  removeStaleTemporaries(dir_);
  writer_.emplace(case_, SamplesCsvWriter::Mode::Resume, extra_columns_);
  std::vector<std::string> varied_keys, target_names;
  if (case_.monte_carlo)
    for (const auto& v : case_.monte_carlo->vary) varied_keys.push_back(v.key);
  for (const auto& t : case_.targets) target_names.push_back(t.name);
  std::vector<SampleResult> rows = readSamplesCsv(csv_path_, varied_keys, target_names, criterionColumnNames(case_.targets),
                                                    regionColumnNames(case_.release.region), extra_columns_,
                                                    extra_columns_.empty() ? nullptr : &kept_extra_);
  const auto kept = static_cast<std::int64_t>(rows.size());
  const bool open_ended = !extra_columns_.empty();  // (as many rows as the run makes)
  if (kept != writer_->rows() || (kept > ck_.samples_requested && !open_ended))
    throw Error("cannot resume " + dir_.string() + ": samples.csv has " + std::to_string(writer_->rows()) +
                " rows, more than the campaign's " + std::to_string(ck_.samples_requested) + " samples or unreadable");
  if (open_ended) samples.resize(rows.size());
  std::move(rows.begin(), rows.end(), samples.begin());
  checkpoint(kept, false);
  return kept;
}

void OutputFolder::startOver() {
  if (!opt_.resume && !opt_.overwrite && fs::exists(checkpoint_path_)) {
    // A forgotten --resume must not throw an interrupted campaign's samples away.
    std::optional<Checkpoint> old;
    try {
      old = readCheckpoint(checkpoint_path_);
    } catch (const std::exception&) {  // unreadable: nothing that could be resumed
    }
    if (old && !old->complete && old->samples_done > 0) {
      const std::string done = std::to_string(old->samples_done) + " of " + std::to_string(old->samples_requested) +
                               " samples done";
      if (const std::string writer = foreignWriter(*old); !writer.empty())
        throw InputError(what_ + " holds an interrupted campaign (" + done + ") written by " + writer +
                         ", which this icetraj cannot resume: complete it with that icetraj, or pass --overwrite to "
                         "start over (" + where(case_) + ")");
      throw InputError(what_ + " holds an interrupted campaign (" + done +
                       "): pass --resume to complete it, or --overwrite to start over (" + where(case_) + ")");
    }
  }
  // A previous run's own outputs go, so that none of them (a footprint, a trajectory or plot
  // of a run with more samples) is mistaken for this run's. Other files stay.
  removeStaleTemporaries(dir_);
  std::error_code ec;
  for (const char* f : {"samples.csv", "summary.json", "footprint.csv", "impacts.vtu", "exceedance.csv"}) fs::remove(dir_ / f, ec);
  for (const char* d : {"trajectories", "plots"}) fs::remove_all(dir_ / d, ec);
  // The checkpoint first: a kill between the two leaves a checkpoint and no samples.csv (or
  // an old one that --resume checks), never a new samples.csv that --resume must refuse.
  ck_.samples_done = 0;
  writeCheckpoint();
  writer_.emplace(case_, SamplesCsvWriter::Mode::Truncate, extra_columns_);
}

void OutputFolder::checkpoint(std::int64_t samples_done, bool stopped_early) {
  ck_.samples_done = samples_done;
  ck_.stopped_early = stopped_early;
  ck_.complete = false;
  ck_.stamp(*writer_);
  writeCheckpoint();
}

void OutputFolder::finish(std::int64_t samples_done, bool stopped_early) {
  writer_->close();  // (a checkpoint that says complete must not outlive the rows it counts)
  ck_.samples_done = samples_done;
  ck_.stopped_early = stopped_early;
  ck_.complete = true;
  ck_.stamp(*writer_);
  writeCheckpoint();
}

void OutputFolder::writeCheckpoint() { writeFileAtomic(checkpoint_path_, checkpointJson(ck_)); }

std::int64_t prepareOnRoot(Comm& comm, bool here, const std::function<std::int64_t()>& prepare) {
  int status = 0;  // 0 ok, 1 InputError, 2 other error
  std::string message;
  std::int64_t kept = 0;
  if (here) {
    try {
      kept = prepare();
    } catch (const InputError& e) {
      status = 1;
      message = e.what();
    } catch (const std::exception& e) {
      status = 2;
      message = e.what();
    }
  }
  if (comm.on()) {
    comm.bcast(&status, sizeof status);
    comm.bcast(message);
    comm.bcast(&kept, sizeof kept);
  }
  if (status == 1) throw InputError(message);
  if (status == 2) throw Error(message);
  return kept;
}

}  // namespace icetraj::io::detail

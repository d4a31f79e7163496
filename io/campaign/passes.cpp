// The passes of a campaign over the lane engine: the replays of recorded trajectories that this
// run does not integrate, and the main pass with its in-order writes, its stop rule and, under
// MPI, its messages and the gather.
#include <omp.h>

#include <algorithm>
#include <mutex>

#include "io/campaign/detail/campaign_run.hpp"
#include "io/outputs/samples_csv.hpp"
#include "kernel/error.hpp"

namespace icetraj::io::detail {

void replayTrajectories(CampaignRun& run) {
  if (!run.root || run.n_traj == 0) return;
  std::vector<std::int64_t> replay;
  for (std::int64_t i = 0; i < run.n_traj; ++i)
    if (!run.share->runsHere(i)) replay.push_back(i);
  if (replay.empty()) return;
  std::vector<SampleResult> again(replay.size());
  const std::atomic<std::int64_t> no_limit{run.plan.n};
  LaneJob job;
  job.count = static_cast<std::int64_t>(replay.size());
  job.sample_at = [&](std::int64_t pos) { return replay[static_cast<std::size_t>(pos)]; };
  job.record = [](std::int64_t) { return true; };
  job.finished = [&](std::int64_t i, SampleResult&& r) {
    const auto k = static_cast<std::size_t>(std::lower_bound(replay.begin(), replay.end(), i) - replay.begin());
    again[k] = std::move(r);
  };
  job.after_finish = [] {};
  job.limit = &no_limit;
  job.trajectory_budget = &run.trajectory_budget;
  run.steps += runLanes(run.lanes, std::min<std::size_t>(run.batch, replay.size()), run.res.trajectories, job).steps;
  for (std::size_t k = 0; k < replay.size(); ++k) {
    const std::int64_t i = replay[k];
    if (i < run.kept && samplesCsvRow(again[k]) != samplesCsvRow(run.res.samples[static_cast<std::size_t>(i)]))
      throw Error("cannot resume " + run.c.output.dir + ": sample " + std::to_string(i) +
                  " computes differently from its row in samples.csv (was it written by another build of "
                  "icetraj, or edited?); run without --resume to start over");
  }
}

namespace {

/// The main pass: what its threads share while they run and write, and the messages of the
/// ranks. Rank 0 writes (flushRoot), the other ranks send their chunks (flushWorker).
class MainPass {
 public:
  explicit MainPass(CampaignRun& run)
      : run_(run), comm_(run.comm), received_(static_cast<std::size_t>(run.plan.chunks), 0),
        rank_done_(static_cast<std::size_t>(comm_.size()), 0), stop_sent_(static_cast<std::size_t>(comm_.size()), 0),
        done_count_(run.kept), progress_(run.progress.emplace(run.plan.n, run.kept, run.opt.quiet || !run.root)) {}

  void run() {
    integrate();
    if (run_.root) gatherRoot();
    else finishWorker();
    if (comm_.on()) settleMessages();
  }

 private:
  /// This rank's chunks on its threads; a thread that harvested samples writes (or sends) what
  /// is ready, when no other thread is doing so.
  void integrate() {
    ChunkShare& share = *run_.share;
    LaneJob job;
    job.count = share.count();
    job.sample_at = [&](std::int64_t pos) { return share.sampleAt(pos); };
    job.record = [&](std::int64_t i) { return i < run_.n_traj; };
    job.finished = [&](std::int64_t i, SampleResult&& r) {
      run_.res.samples[static_cast<std::size_t>(i)] = std::move(r);
      share.left(i / run_.plan.chunk).fetch_sub(1);
      done_count_.fetch_add(1);
    };
    job.after_finish = [&] {
      // try_lock: while one thread writes a chunk (and its checkpoint), the others go on
      // integrating instead of queueing behind it; the writer takes every chunk that is ready,
      // and the flush after runLanes takes what is left.
      std::unique_lock<std::mutex> lk(write_mu_, std::try_to_lock);
      if (lk.owns_lock()) {
        if (run_.root) flushRoot();
        else flushWorker();
        lk.unlock();
      }
      if (run_.root && omp_get_thread_num() == 0) progress_.update(std::min(done_count_.load(), run_.plan.n));
    };
    job.limit = &run_.limit;
    job.trajectory_budget = &run_.trajectory_budget;
    const LaneStats st = runLanes(run_.lanes, run_.batch, run_.res.trajectories, job);
    run_.steps += st.steps;
    if (job.count > 0) run_.threads = st.threads;
  }

  /// Rank 0: a message from another rank (a chunk of rows, or that it is done).
  void handleMessage(const Pending& p) {
    const std::vector<char> b = comm_.recv(p);
    if (p.tag == kTagDone) {
      rank_done_[static_cast<std::size_t>(p.source)] = 1;
      return;
    }
    // Unpacked straight into place; rows past the limit (sent before the stop reached the
    // rank) are dropped.
    const std::int64_t q = chunkOf(b);
    if (q * run_.plan.chunk >= run_.limit.load()) return;
    done_count_ += unpackChunk(b, run_.res.samples);
    received_[static_cast<std::size_t>(q)] = 1;
  }

  /// Rank 0: writes every chunk that is ready, in order, and judges the stop rule after each.
  void flushRoot() {
    Pending p;
    while (comm_.on() && comm_.iprobe(Comm::anySource(), Comm::anyTag(), p)) handleMessage(p);
    const CampaignPlan& plan = run_.plan;
    while (run_.written < run_.limit.load()) {
      const std::int64_t w = run_.written, q = w / plan.chunk, e = plan.chunkEnd(q);
      const bool ready = run_.share->owner(q) == 0 ? run_.share->left(q).load() == 0 : received_[std::size_t(q)] != 0;
      if (!ready) break;
      const std::span<const SampleResult> rows(run_.res.samples.data() + w, static_cast<std::size_t>(e - w));
      if (run_.folder) run_.folder->append(rows);
      if (plan.rule.on)
        for (const SampleResult& r : rows) run_.stop_hits += plan.rule.counts(r);
      run_.written = e;
      if (plan.rule.met(run_.stop_hits, e) && e < run_.limit.load()) stopAt(e);
      if (run_.folder) run_.folder->checkpoint(e, run_.res.stopped_early);
    }
  }

  /// Rank 0: stop_when is met at sample w: no sample from w on is part of the campaign, and the
  /// ranks still running hear so.
  void stopAt(std::int64_t w) {
    run_.limit = w;
    run_.res.stopped_early = w < run_.plan.n;
    for (int r = 1; r < comm_.size(); ++r) {
      if (rank_done_[static_cast<std::size_t>(r)]) continue;
      comm_.isend(packLimit(w), r, kTagStop);
      stop_sent_[static_cast<std::size_t>(r)] = 1;
    }
  }

  /// Ranks > 0: sends every own chunk that is done, in order; notices a stop.
  void flushWorker() {
    Pending p;
    if (!stop_received_ && comm_.iprobe(0, kTagStop, p)) {
      run_.limit = std::min(run_.limit.load(), unpackLimit(comm_.recv(p)));
      stop_received_ = true;
    }
    const auto& segments = run_.share->segments();
    while (next_segment_ < segments.size()) {
      const ChunkShare::Segment& s = segments[next_segment_];
      if (s.chunk * run_.plan.chunk >= run_.limit.load()) {
        next_segment_ = segments.size();
        break;
      }
      if (run_.share->left(s.chunk).load() != 0) break;
      const std::int64_t e = run_.plan.chunkEnd(s.chunk);
      comm_.isend(packChunk(s.chunk, std::span<const SampleResult>(run_.res.samples.data() + s.start,
                                                                 static_cast<std::size_t>(e - s.start))),
                  0, kTagChunk);
      ++next_segment_;
    }
  }

  /// Rank 0: what is left to write, and every other rank's rows until each says it is done.
  void gatherRoot() {
    flushRoot();
    while (comm_.on()) {
      bool all_done = true;
      for (int r = 1; r < comm_.size(); ++r) all_done = all_done && rank_done_[static_cast<std::size_t>(r)];
      if (all_done) break;
      handleMessage(comm_.probe(Comm::anySource(), Comm::anyTag()));
      flushRoot();
      progress_.update(std::min(done_count_.load(), run_.plan.n));
    }
    ICETRAJ_CHECK(run_.written >= run_.limit.load(), "campaign ended with rows unwritten");
  }

  void finishWorker() {
    flushWorker();
    comm_.isend({}, 0, kTagDone);
  }

  /// Every rank: a stop message sent after its rank had stopped looking is collected, every
  /// send completes, and rank 0 learns the step count of all.
  void settleMessages() {
    comm_.bcast(stop_sent_.data(), comm_.size());
    if (!run_.root && stop_sent_[static_cast<std::size_t>(comm_.rank())] && !stop_received_)
      comm_.recv(comm_.probe(0, kTagStop));
    comm_.waitAll();
    run_.steps = comm_.sumToRoot(run_.steps);
  }

  CampaignRun& run_;
  Comm& comm_;
  std::mutex write_mu_;
  std::vector<char> received_;   // rank 0: chunks other ranks sent
  std::vector<char> rank_done_;  // rank 0: ranks that sent everything
  std::vector<char> stop_sent_;  // rank 0: ranks sent a stop
  std::size_t next_segment_ = 0;  // ranks > 0: the next own chunk to send
  bool stop_received_ = false;    // ranks > 0
  std::atomic<std::int64_t> done_count_;
  Progress& progress_;
};

}  // namespace

void runMainPass(CampaignRun& run) { MainPass(run).run(); }

}  // namespace icetraj::io::detail

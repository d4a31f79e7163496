// The lane engine: each OpenMP thread runs a LaneWorker over its batch of lanes. A worker's loop
// is refill (the free lanes take the next samples), step (the integrator advances every lane),
// harvest (finished lanes become results, recorded lanes a point) and compact (running lanes
// move to the front), until no sample is left.
#include "io/campaign/detail/lanes.hpp"

#include <omp.h>

#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <utility>

#include "io/campaign/detail/plan.hpp"
#include "io/results/criteria_eval.hpp"
#include "kernel/batch.hpp"
#include "kernel/error.hpp"
#include "kernel/rotation.hpp"

namespace icetraj::io::detail {

using kernel::FragmentParams;
using kernel::FragmentState;
using kernel::Status;

void TrajectoryBudget::add(std::int64_t n) {
  const std::int64_t total = points.fetch_add(n) + n;
  const double bytes = double(total) * double(sizeof(TrajectoryPoint));
  if (limit_bytes > 0 && bytes > limit_bytes)
    throw InputError("output.trajectories: the " + std::to_string(asked) + " trajectories asked for hold " +
                     std::to_string(total) + " points (" + std::to_string(static_cast<long long>(bytes / 1e6)) +
                     " MB) and are still growing, past the " + std::to_string(static_cast<long long>(limit_bytes / 1e6)) +
                     " MB they may take in memory until the outputs are written (a quarter of this machine's, by default): " +
                     "ask for fewer (" + where + ")");
}

namespace {

/// The result of a finished lane: its event, the target hits on the stop plane, and why it
/// failed.
SampleResult harvest(const LaneSetup& lanes, const kernel::ParticleBatch& b, std::size_t lane, std::int64_t sample,
                     const std::vector<double>& varied, const std::vector<double>& release) {
  const Case& c = lanes.setup.baseCase();
  const kernel::LaneEvent& ev = b.event(lane);
  SampleResult r;
  r.sample = sample;
  r.varied = varied;
  r.release = release;
  r.status = b.status(lane);
  r.t = ev.t;
  r.position = ev.state.position;
  r.velocity = ev.state.velocity;
  r.mass = b.param(kernel::par::kMass)[lane];
  const kernel::Vec3 w = lanes.setup.integrator().airVelocity(r.position);
  const double rx = r.velocity[0] - w[0], ry = r.velocity[1] - w[1], rz = r.velocity[2] - w[2];
  r.speed_rel = std::sqrt(rx * rx + ry * ry + rz * rz);
  const double v2 = r.velocity[0] * r.velocity[0] + r.velocity[1] * r.velocity[1] + r.velocity[2] * r.velocity[2];
  r.kinetic_energy = 0.5 * r.mass * v2;
  r.hits.assign(c.targets.size(), 0);
  if (r.status == Status::Crossed && lanes.frame)
    for (std::size_t k = 0; k < c.targets.size(); ++k)
      r.hits[k] = targetContains(c.targets[k], *lanes.frame, r.position, lanes.dims) ? 1 : 0;
  r.criteria = criterionFlags(c.targets, r);  // (empty without criteria)
  // The kernel flags both a non-finite state and a flowfield that could not be evaluated (a mesh
  // cell's Newton inversion that did not converge) with kFlowFailed; only mesh fields can fail to
  // evaluate, so elsewhere the reason is the state.
  if (r.status == Status::Failed)
    r.reason = ev.flow_flag != kernel::kFlowFailed ? "failed"
               : c.flowfield.type == FlowfieldType::Mesh
                   ? "non-finite state or flowfield evaluation failed (mesh cell inversion did not converge)"
                   : "non-finite state";
  return r;
}

/// A sample whose drawn inputs describe no fragment (a normal draw of a negative length, ...):
/// failed before it starts, with the reason (without the value, so that reasons count).
SampleResult invalidSample(const CampaignSetup& setup, std::int64_t sample, const std::vector<double>& varied,
                           const std::vector<double>& release, const std::string& what) {
  const Case& c = setup.baseCase();
  SampleResult r;
  r.sample = sample;
  r.varied = varied;
  r.release = release;
  if (setup.region() && release.empty())  // failed before its point was drawn: the columns stay
    r.release.assign(regionColumnNames(c.release.region).size(), std::numeric_limits<double>::quiet_NaN());
  r.status = Status::Failed;
  r.t = 0;
  r.position = release.size() >= 3 ? Vec3{release[0], release[1], release[2]} : c.release.position;
  r.velocity = c.release.velocity;
  r.speed_rel = r.kinetic_energy = r.mass = std::numeric_limits<double>::quiet_NaN();
  r.hits.assign(c.targets.size(), 0);
  r.criteria = criterionFlags(c.targets, r);
  std::string why = what;
  if (const std::size_t k = why.find(" (got"); k != std::string::npos) why.resize(k);
  r.reason = "invalid sampled inputs: " + why;
  return r;
}

TrajectoryPoint pointOf(const kernel::Integrator& integ, const kernel::ParticleBatch& b, std::size_t lane, double t,
                        const FragmentState& s) {
  TrajectoryPoint p;
  p.t = t;
  p.position = s.position;
  p.velocity = s.velocity;
  const kernel::LaneDiagnostics d = integ.diagnose(b, lane, s);
  p.alpha = d.alpha;
  p.beta = d.beta;
  p.speed_rel = d.speed_rel;
  p.cl = d.cl;
  p.cd = d.cd;
  p.cm = d.cm;
  p.delta = s.delta;
  p.delta_rate = s.delta_rate;
  p.q = s.q;
  p.body_rates = s.body_rates;
  if (b.model() == kernel::Model::Dof6) {
    const kernel::EulerAngles e = kernel::eulerFromQuat(s.q);
    p.psi = e.psi;
    p.theta = e.theta;
    p.phi = e.phi;
  }
  return p;
}

/// What the threads of one runLanes call share: the next position to hand out, and the stop
/// after a failure.
struct LanePool {
  std::atomic<std::int64_t> next{0}, steps{0};
  std::atomic<bool> abort{false};
};

/// One thread's batch of B lanes and the samples in them.
class LaneWorker {
 public:
  LaneWorker(const LaneSetup& lanes, std::size_t B, std::vector<Trajectory>& trajs, const LaneJob& job, LanePool& pool)
      : lanes_(lanes), integ_(lanes.setup.integrator()), trajs_(trajs), job_(job), pool_(pool),
        batch_(lanes.setup.baseCase().model, B), B_(B), sample_(B, -1), record_(B, 0), varied_(B), release_(B),
        work_(lanes.setup.baseCase()) {}

  /// Runs lanes until the pool has no sample left for this thread.
  void run() {
    for (;;) {
      any_finished_ = false;
      refill(job_.limit->load(std::memory_order_relaxed));
      if (active_ == 0) {
        if (any_finished_) job_.after_finish();
        break;
      }
      integ_.step(batch_);
      steps_ += static_cast<std::int64_t>(active_);
      const std::int64_t limit = job_.limit->load(std::memory_order_relaxed);
      if (harvestFinished(limit)) compact(limit);
      if (any_finished_) job_.after_finish();
    }
    pool_.steps += steps_;
  }

 private:
  /// Free lanes take the next positions' samples (positions come in sample order: the first at
  /// or past `limit` ends the pool for this thread).
  void refill(std::int64_t limit) {
    while (!pool_dry_ && active_ < B_) {
      const std::int64_t pos = pool_.abort.load(std::memory_order_relaxed) ? job_.count : pool_.next.fetch_add(1);
      const std::int64_t i = pos < job_.count ? job_.sample_at(pos) : limit;
      if (i >= limit) {
        pool_dry_ = true;
        break;
      }
      try {
        lanes_.setup.drawSample(i, lanes_.design, work_, varied_[active_], state_, params_, &release_[active_]);
        batch_.set(active_, state_, params_, 0.0);
      } catch (const Error& e) {
        job_.finished(i, invalidSample(lanes_.setup, i, varied_[active_], release_[active_], e.what()));
        any_finished_ = true;
        continue;
      }
      sample_[active_] = i;
      record_[active_] = job_.record(i) ? 1 : 0;
      if (record_[active_]) recordPoint(i, pointOf(integ_, batch_, active_, 0.0, state_));
      ++active_;
    }
  }

  /// Records the step's point of each recorded lane and harvests the finished lanes; whether a
  /// lane is gone (finished, or past `limit`: an adaptive stop).
  bool harvestFinished(std::int64_t limit) {
    bool any_gone = false;
    for (std::size_t l = 0; l < active_; ++l) {
      const std::int64_t i = sample_[l];
      const bool finished = batch_.status(l) != Status::Active;
      if (record_[l]) {
        const auto& ev = batch_.event(l);
        recordPoint(i, finished ? pointOf(integ_, batch_, l, ev.t, ev.state)
                                : pointOf(integ_, batch_, l, batch_.time()[l], batch_.get(l)));
      }
      if (finished) {
        job_.finished(i, harvest(lanes_, batch_, l, i, varied_[l], release_[l]));
        any_finished_ = true;
      }
      any_gone = any_gone || finished || i >= limit;
    }
    return any_gone;
  }

  /// Keeps running lanes in front: the last running lane moves into each free slot. Lanes past
  /// `limit` are dropped unfinished.
  void compact(std::int64_t limit) {
    auto gone = [&](std::size_t l) { return batch_.status(l) != Status::Active || sample_[l] >= limit; };
    for (std::size_t l = 0; l < active_;) {
      if (!gone(l)) {
        ++l;
        continue;
      }
      --active_;
      if (l != active_) {
        batch_.moveLane(active_, l);
        sample_[l] = sample_[active_];
        record_[l] = record_[active_];
        std::swap(varied_[l], varied_[active_]);
        std::swap(release_[l], release_[active_]);
      }
    }
  }

  void recordPoint(std::int64_t sample, const TrajectoryPoint& p) {
    trajs_[static_cast<std::size_t>(sample)].points.push_back(p);
    // Counted every 4096 points: the budget's atomic is not touched every step.
    if (job_.trajectory_budget && ++points_ == 4096) job_.trajectory_budget->add(std::exchange(points_, 0));
  }

  const LaneSetup& lanes_;
  const kernel::Integrator& integ_;
  std::vector<Trajectory>& trajs_;
  const LaneJob& job_;
  LanePool& pool_;
  kernel::ParticleBatch batch_;
  std::size_t B_;
  std::vector<std::int64_t> sample_;      // lane -> sample
  std::vector<char> record_;              // lane -> its trajectory is kept
  std::vector<std::vector<double>> varied_;  // lane -> its sample's varied values
  std::vector<std::vector<double>> release_;  // lane -> its sample's release.region columns
  Case work_;                             // the case with a sample's values applied
  FragmentState state_;
  FragmentParams params_;
  std::size_t active_ = 0;  // lanes [0, active_) are running
  bool pool_dry_ = false;
  bool any_finished_ = false;
  std::int64_t steps_ = 0;
  std::int64_t points_ = 0;  // recorded, not yet added to the budget
};

}  // namespace

LaneStats runLanes(const LaneSetup& lanes, std::size_t B, std::vector<Trajectory>& trajs, const LaneJob& job) {
  LaneStats stats;
  if (job.count <= 0) return stats;
  LanePool pool;
  std::exception_ptr failure;
  std::mutex failure_mu;
  int threads_used = 1;
#pragma omp parallel
  {
#pragma omp single
    threads_used = omp_get_num_threads();
    try {
      LaneWorker(lanes, B, trajs, job, pool).run();
    } catch (...) {
      std::lock_guard<std::mutex> lk(failure_mu);
      if (!failure) failure = std::current_exception();
      pool.abort = true;
    }
  }
  if (failure) std::rethrow_exception(failure);
  stats.threads = threads_used;
  stats.steps = pool.steps.load();
  return stats;
}

}  // namespace icetraj::io::detail

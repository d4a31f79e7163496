#include "io/campaign.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <sstream>

#include "io/aero_csv.hpp"
#include "io/flowfield_factory.hpp"
#include "io/case_file.hpp"
#include "io/outputs.hpp"
#include "io/sampling.hpp"
#include "io/surface_file.hpp"
#include "io/tally.hpp"
#include "kernel/atmosphere.hpp"
#include "kernel/error.hpp"
#include "kernel/mass_properties.hpp"
#include "kernel/rotation.hpp"

namespace icetraj::io {

namespace fs = std::filesystem;
using kernel::AeroModel;
using kernel::FragmentParams;
using kernel::FragmentState;
using kernel::Model;
using kernel::Status;

struct CampaignSetup::Tables {
  std::optional<kernel::AeroTable1D> table;
  std::optional<kernel::AeroTable6> table6;
};

struct CampaignSetup::MeshShape {
  kernel::MassProperties unit;  // at density 1 and scale 1
};

namespace {

std::string where(const Case& c) { return c.loc.str(); }

kernel::MassProperties shapeProperties(const FragmentSpec& f) {
  switch (f.shape) {
    case Shape::SquarePlate: return kernel::squarePlate(f.length, f.thickness, f.density);
    case Shape::RectangularPlate: return kernel::rectangularPlate(f.length, f.breadth, f.thickness, f.density);
    case Shape::Box: return kernel::box(f.length, f.breadth, f.thickness, f.density);
    case Shape::Disk: return kernel::disk(f.diameter, f.thickness, f.density);
    case Shape::SemicircularShell: return kernel::semicircularShell(f.length, f.diameter, f.thickness, f.density);
    case Shape::HemisphericalShell: return kernel::hemisphericalShell(f.diameter, f.thickness, f.density);
    case Shape::Mesh: break;
  }
  throw Error("shapeProperties: mesh shapes are handled by the caller");
}

}  // namespace

CampaignSetup::CampaignSetup(const Case& c) : case_(c), tables_(std::make_unique<Tables>()) {
  if (c.integration.method != "rk4")
    throw InputError("integration.method: only rk4 is available (got \"" + c.integration.method + "\") (" + where(c) + ")");
  if (c.model == Model::Dof3 && (c.gravity[2] != 0 || c.flowfield.velocity[2] != 0 || c.release.position[2] != 0 ||
                                 c.release.velocity[2] != 0))
    throw InputError("model: 3dof moves in the x-y plane; gravity, flowfield.velocity, release.position and "
                     "release.velocity must have z = 0 (" + where(c) + ")");
  rho_ = c.density ? *c.density : kernel::isaAtmosphere(c.pressure_altitude, c.temperature).density;
  flow_ = makeFlow(c);
  if (c.aero.model == AeroModel::Table) tables_->table = readAeroTable(c.aero.table);
  if (c.aero.model == AeroModel::Table6) tables_->table6 = readAeroTable6(c.aero.table, c.aero.table6_fold);
  if (c.fragment.shape == Shape::Mesh) {
    mesh_shape_ = std::make_shared<MeshShape>();
    mesh_shape_->unit = kernel::polyhedron(readSurface(c.fragment.file), 1.0);
  }
  kernel::IntegratorConfig cfg;
  cfg.model = c.model;
  cfg.aero = c.aero.model;
  cfg.dt = c.integration.dt;
  cfg.t_max = c.integration.t_max;
  cfg.gravity = c.gravity;
  cfg.air_density = rho_;
  cfg.side_force_coefficient = c.aero.side_force_coefficient;
  cfg.sphere_drag_coefficient = c.aero.drag_coefficient;
  cfg.table = tables_->table ? &*tables_->table : nullptr;
  cfg.table6 = tables_->table6 ? &*tables_->table6 : nullptr;
  if (c.stop.plane) cfg.stop_plane = kernel::StopPlane{c.stop.plane->point, c.stop.plane->normal};
  cfg.stop_on_impact = c.stop.on_impact;
  integrator_ = std::make_unique<kernel::Integrator>(cfg, *flow_);
  // Check the nominal fragment now, so that bad sizes fail before any work starts.
  FragmentState s;
  FragmentParams p;
  fragmentOf(c, s, p);
}

CampaignSetup::~CampaignSetup() = default;

void CampaignSetup::fragmentOf(const Case& c, FragmentState& s, FragmentParams& p) const {
  const FragmentSpec& f = c.fragment;
  kernel::MassProperties mp;
  if (f.shape == Shape::Mesh) {
    // Polyhedral integrals once at unit scale and density; scaled here (m ~ s^3, I ~ s^5).
    if (!(f.density > 0)) throw InputError("fragment.density must be > 0");
    if (!(f.mesh_scale > 0)) throw InputError("fragment.scale must be > 0");
    const double sc = f.mesh_scale, s3 = sc * sc * sc;
    mp = mesh_shape_->unit;
    mp.mass *= f.density * s3;
    mp.volume *= s3;
    for (auto& row : mp.inertia)
      for (double& x : row) x *= f.density * s3 * sc * sc;
    mp.reference_area *= sc * sc;
    mp.reference_length *= sc;
  } else {
    mp = shapeProperties(f);
  }
  p.mass = f.mass.value_or(mp.mass);
  if (f.inertia) {
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) p.inertia[r][k] = (*f.inertia)[3 * r + k];
  } else {
    p.inertia = mp.inertia;
    if (f.mass) {  // a mass override scales the shape's inertia with it
      const double k = *f.mass / mp.mass;
      for (auto& row : p.inertia)
        for (double& x : row) x *= k;
    }
  }
  p.area = f.reference_area.value_or(mp.reference_area);
  p.chord = f.reference_length.value_or(mp.reference_length);
  p.damping = c.aero.damping;
  if (!c.aero.damping_per_axis) p.damping = {c.aero.damping[0], c.aero.damping[0], c.aero.damping[0]};
  if (c.monte_carlo && c.monte_carlo->damping_scaling) {
    // Eq 6.1: Cdamp = Cdamp0 (L / L0)^2, L the fragment length.
    const auto& ds = *c.monte_carlo->damping_scaling;
    const double k = std::pow(f.length / ds.reference_length, ds.exponent);
    for (double& d : p.damping) d *= k;
  }
  p.lift_factor = c.aero.lift_factor;
  p.drag_factor = c.aero.drag_factor;
  // Per sample, so that Monte Carlo may vary the atmosphere too.
  p.air_density = c.density ? *c.density : kernel::isaAtmosphere(c.pressure_altitude, c.temperature).density;
  s = FragmentState{};
  s.position = c.release.position;
  s.velocity = c.release.velocity;
  if (c.model == Model::Dof6) {
    if (c.release.quaternion) s.q = *c.release.quaternion;
    else if (c.release.euler) s.q = kernel::quatFromEuler((*c.release.euler)[0], (*c.release.euler)[1], (*c.release.euler)[2]);
    s.body_rates = c.release.body_rates;
  } else {
    s.delta = c.release.orientation;
    s.delta_rate = c.release.angular_velocity;
  }
}

void CampaignSetup::drawSample(std::int64_t i, std::uint64_t seed, Case& work, std::vector<double>& varied,
                               FragmentState& state, FragmentParams& params) const {
  varied.clear();
  if (case_.monte_carlo) {
    const auto& vary = case_.monte_carlo->vary;
    for (std::size_t j = 0; j < vary.size(); ++j) {
      const double u = uniform01(seed, static_cast<std::uint64_t>(i), j);
      const double x = drawFrom(vary[j].dist, u);
      double* slot = numericKey(work, vary[j].key);
      ICETRAJ_CHECK(slot != nullptr, "vary key vanished: " + vary[j].key);
      *slot = x;
      if (vary[j].key == "aero.damping") work.aero.damping = {x, x, x};
      varied.push_back(x);
    }
  }
  fragmentOf(work, state, params);
}

namespace {

/// Progress on stderr: a line every few seconds (a bar when stderr is a terminal).
class Progress {
 public:
  Progress(std::int64_t total, bool quiet) : total_(total), quiet_(quiet), tty_(isatty(2)) {
    start_ = last_ = std::chrono::steady_clock::now();
  }
  void update(std::int64_t done) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (since < (tty_ ? 0.25 : 5.0) && done < total_) return;
    last_ = now;
    const double el = std::chrono::duration<double>(now - start_).count();
    const double rate = el > 0 ? done / el : 0;
    const double eta = rate > 0 ? (total_ - done) / rate : 0;
    if (tty_) {
      const int w = 30, fill = total_ ? static_cast<int>(w * done / total_) : w;
      std::fprintf(stderr, "\r[%.*s%*s] %lld/%lld  %.0f samples/s  ETA %.0f s ", fill,
                   "##############################", w - fill, "", (long long)done, (long long)total_, rate, eta);
      if (done >= total_) std::fprintf(stderr, "\n");
    } else {
      std::fprintf(stderr, "icetraj: %lld/%lld samples, %.0f samples/s, ETA %.0f s\n", (long long)done,
                   (long long)total_, rate, eta);
    }
  }

 private:
  std::int64_t total_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

SampleResult harvest(const CampaignSetup& setup, const kernel::ParticleBatch& b, std::size_t lane, std::int64_t sample,
                     const std::vector<double>& varied, const std::optional<PlaneFrame>& frame, int dims) {
  const Case& c = setup.baseCase();
  const kernel::LaneEvent& ev = b.event(lane);
  SampleResult r;
  r.sample = sample;
  r.varied = varied;
  r.status = b.status(lane);
  r.t = ev.t;
  r.position = ev.state.position;
  r.velocity = ev.state.velocity;
  r.mass = b.param(kernel::par::kMass)[lane];
  const kernel::Vec3 w = setup.integrator().airVelocity(r.position);
  const double rx = r.velocity[0] - w[0], ry = r.velocity[1] - w[1], rz = r.velocity[2] - w[2];
  r.speed_rel = std::sqrt(rx * rx + ry * ry + rz * rz);
  const double v2 = r.velocity[0] * r.velocity[0] + r.velocity[1] * r.velocity[1] + r.velocity[2] * r.velocity[2];
  r.kinetic_energy = 0.5 * r.mass * v2;
  r.hits.assign(c.targets.size(), 0);
  if (r.status == Status::Crossed && frame)
    for (std::size_t k = 0; k < c.targets.size(); ++k)
      r.hits[k] = targetContains(c.targets[k], *frame, r.position, dims) ? 1 : 0;
  if (r.status == Status::Failed)
    r.reason = ev.flow_flag == kernel::kFlowFailed ? "non-finite state or flowfield evaluation failed" : "failed";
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
  if (b.model() == Model::Dof6) {
    const kernel::EulerAngles e = kernel::eulerFromQuat(s.q);
    p.psi = e.psi;
    p.theta = e.theta;
    p.phi = e.phi;
  }
  return p;
}

fs::path plotScript() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const fs::path& cand : {exe.parent_path() / "icetraj-plot", exe.parent_path() / "../tools/icetraj-plot"})
      if (fs::exists(cand)) return cand;
  }
  return {};
}

}  // namespace

CampaignResult runCampaign(const Case& c0, const CampaignOptions& opt) {
  Case c = c0;
  if (opt.out_dir) c.output.dir = *opt.out_dir;
  if (opt.samples || opt.seed) {
    if (!c.monte_carlo) c.monte_carlo = MonteCarloSpec{};
    if (opt.samples) c.monte_carlo->samples = *opt.samples;
    if (opt.seed) c.monte_carlo->seed = *opt.seed;
  }
  if (c.monte_carlo && c.monte_carlo->sampling != "random")
    throw InputError("monte_carlo.sampling: \"" + c.monte_carlo->sampling +
                     "\" is not implemented yet; use random (" + where(c) + ")");
  const std::int64_t n = c.monte_carlo ? c.monte_carlo->samples : 1;
  if (n < 1) throw InputError("monte_carlo.samples must be >= 1");
  const std::uint64_t seed = c.monte_carlo ? c.monte_carlo->seed : 0;
  const CampaignSetup setup(c);
  const auto t_start = std::chrono::steady_clock::now();

  std::optional<PlaneFrame> frame;
  if (c.stop.plane) frame = makePlaneFrame(*c.stop.plane);
  const int dims = c.model == Model::Dof3 ? 1 : 2;
  const std::int64_t n_traj = std::min<std::int64_t>(n, std::max(0, c.output.trajectories));

  CampaignResult res;
  for (const auto& v : c.monte_carlo ? c.monte_carlo->vary : std::vector<VarySpec>{}) res.varied_keys.push_back(v.key);
  res.samples.resize(static_cast<std::size_t>(n));
  res.trajectories.resize(static_cast<std::size_t>(n_traj));
  for (std::int64_t k = 0; k < n_traj; ++k) res.trajectories[k].sample = k;

  std::optional<SamplesCsvWriter> writer;
  if (opt.write_outputs) {
    fs::create_directories(c.output.dir);
    writer.emplace(c);
  }
  // Samples are handed out in chunks; a chunk's rows are appended to samples.csv (in order) as
  // soon as every sample before it is done, so an interrupted run keeps what it finished.
  const std::int64_t chunk = std::max<std::int64_t>(256, std::min<std::int64_t>(8192, n / 16 + 1));
  std::atomic<std::int64_t> next{0}, done{0};
  std::vector<std::atomic<std::int32_t>> chunk_left(static_cast<std::size_t>((n + chunk - 1) / chunk));
  for (std::size_t k = 0; k < chunk_left.size(); ++k)
    chunk_left[k] = static_cast<std::int32_t>(std::min<std::int64_t>(chunk, n - static_cast<std::int64_t>(k) * chunk));
  std::mutex write_mu;
  std::int64_t written_chunks = 0;
  std::atomic<std::int64_t> steps_total{0};
  Progress progress(n, opt.quiet);
  std::exception_ptr failure;
  std::mutex failure_mu;

  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  int threads_used = 1;
  const std::size_t B = std::max<std::size_t>(1, std::min<std::size_t>(opt.batch_size, static_cast<std::size_t>(n)));

#pragma omp parallel
  {
#pragma omp single
    threads_used = omp_get_num_threads();
    try {
      const kernel::Integrator& integ = setup.integrator();
      kernel::ParticleBatch batch(c.model, B);
      std::vector<std::int64_t> lane_sample(B, -1);
      std::vector<std::vector<double>> lane_varied(B);
      Case work = c;
      FragmentState s;
      FragmentParams p;
      std::int64_t my_steps = 0;
      std::size_t active = 0;  // lanes [0, active) are running
      bool pool_dry = false;
      auto flush_ready = [&] {
        if (!writer) return;
        std::lock_guard<std::mutex> lk(write_mu);
        while (written_chunks < static_cast<std::int64_t>(chunk_left.size()) && chunk_left[written_chunks] == 0) {
          const std::int64_t a = written_chunks * chunk, e = std::min(n, a + chunk);
          writer->write(std::span<const SampleResult>(res.samples.data() + a, static_cast<std::size_t>(e - a)));
          ++written_chunks;
        }
      };
      for (;;) {
        // Refill free lanes with the next samples.
        while (!pool_dry && active < B) {
          const std::int64_t i = next.fetch_add(1);
          if (i >= n) {
            pool_dry = true;
            break;
          }
          setup.drawSample(i, seed, work, lane_varied[active], s, p);
          batch.set(active, s, p, 0.0);
          lane_sample[active] = i;
          if (i < n_traj) res.trajectories[i].points.push_back(pointOf(integ, batch, active, 0.0, s));
          ++active;
        }
        if (active == 0) break;
        integ.step(batch);
        my_steps += static_cast<std::int64_t>(active);
        bool any_finished = false;
        for (std::size_t l = 0; l < active; ++l) {
          const std::int64_t i = lane_sample[l];
          const bool finished = batch.status(l) != Status::Active;
          if (i < n_traj) {
            if (finished) {
              const auto& ev = batch.event(l);
              res.trajectories[i].points.push_back(pointOf(integ, batch, l, ev.t, ev.state));
            } else {
              res.trajectories[i].points.push_back(pointOf(integ, batch, l, batch.time()[l], batch.get(l)));
            }
          }
          if (finished) {
            res.samples[static_cast<std::size_t>(i)] = harvest(setup, batch, l, i, lane_varied[l], frame, dims);
            chunk_left[static_cast<std::size_t>(i / chunk)].fetch_sub(1);
            done.fetch_add(1);
            any_finished = true;
          }
        }
        if (any_finished) {
          // Keep running lanes in front: move the last running lane into each finished slot.
          std::size_t l = 0;
          while (l < active) {
            if (batch.status(l) != Status::Active) {
              --active;
              if (l != active) {
                batch.moveLane(active, l);
                lane_sample[l] = lane_sample[active];
                std::swap(lane_varied[l], lane_varied[active]);
              }
            } else {
              ++l;
            }
          }
          flush_ready();
          if (omp_get_thread_num() == 0) progress.update(done.load());
        }
      }
      steps_total += my_steps;
      flush_ready();
    } catch (...) {
      std::lock_guard<std::mutex> lk(failure_mu);
      if (!failure) failure = std::current_exception();
      next = n;  // stop handing out samples
    }
  }
  if (failure) std::rethrow_exception(failure);
  progress.update(n);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  res.threads = threads_used;
  res.particle_steps = steps_total.load();

  if (opt.write_outputs) {
    writer->close();
    std::optional<Footprint> fp;
    if (frame) {
      std::vector<double> bins = c.output.footprint_bins;
      if (bins.empty()) bins.assign(dims, 0.25 * 0.3048);
      if (static_cast<int>(bins.size()) > dims) bins.resize(dims);
      if (static_cast<int>(bins.size()) < dims) bins.resize(dims, bins[0]);
      fp.emplace(*frame, bins, frame->origin);
    }
    CampaignTally tally(c.targets, fp);
    for (const auto& r : res.samples) tally.add(r);
    if (tally.footprint()) writeFootprintCsv(fs::path(c.output.dir) / "footprint.csv", *tally.footprint());
    RunInfo info;
    info.seed = seed;
    info.wall_time_s = res.wall_time_s;
    info.threads = res.threads;
    info.processes = 1;
    writeSummaryJson(fs::path(c.output.dir) / "summary.json", c, caseToJson(c), tally, info);
    writeTrajectories(c.output.dir, res.trajectories, c.model);
    if (c.output.plots && opt.plots) {
      const fs::path script = plotScript();
      if (script.empty()) {
        std::fprintf(stderr, "icetraj: warning: icetraj-plot not found next to the program; no plots\n");
      } else {
        const std::string cmd = "'" + script.string() + "' '" + c.output.dir + "'" + (opt.quiet ? " >/dev/null 2>&1" : "");
        if (std::system(cmd.c_str()) != 0)
          std::fprintf(stderr, "icetraj: warning: plotting failed (%s); the data files are complete\n", cmd.c_str());
      }
    }
  }
  return res;
}

}  // namespace icetraj::io

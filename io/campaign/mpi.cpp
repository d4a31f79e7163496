// MPI: the program's environment (MpiEnvironment, public), the campaign's communicator and its
// chunk messages (detail/mpi.hpp). The only file of icetraj that includes mpi.h.
#include "io/campaign/detail/mpi.hpp"

#ifdef ICETRAJ_HAVE_MPI
#include <mpi.h>
#endif

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>

#include "io/campaign/campaign.hpp"
#include "kernel/error.hpp"

namespace icetraj::io {

namespace {

bool launchedByMpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMI_RANK", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

int envInt(std::initializer_list<const char*> names, int fallback) {
  for (const char* v : names)
    if (const char* x = std::getenv(v)) return std::atoi(x);
  return fallback;
}

}  // namespace

int MpiEnvironment::launcherSize() { return envInt({"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "SLURM_NTASKS"}, 1); }
int MpiEnvironment::launcherRank() { return envInt({"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"}, 0); }

bool MpiEnvironment::compiled() {
#ifdef ICETRAJ_HAVE_MPI
  return true;
#else
  return false;
#endif
}

MpiEnvironment::MpiEnvironment([[maybe_unused]] int& argc, [[maybe_unused]] char**& argv) {
#ifdef ICETRAJ_HAVE_MPI
  if (!launchedByMpirun()) return;
  int provided = 0;
  // Threads call MPI one at a time (under the campaign's write lock).
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (provided < MPI_THREAD_SERIALIZED && size_ > 1 && rank_ == 0)
    std::fprintf(stderr, "icetraj: warning: this MPI library does not support MPI_THREAD_SERIALIZED\n");
#else
  (void)launchedByMpirun;
#endif
}

MpiEnvironment::~MpiEnvironment() {
#ifdef ICETRAJ_HAVE_MPI
  if (active_) MPI_Finalize();
#endif
}

void MpiEnvironment::barrier() const {
#ifdef ICETRAJ_HAVE_MPI
  if (active_ && size_ > 1) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

void MpiEnvironment::abortAll([[maybe_unused]] int code) const {
#ifdef ICETRAJ_HAVE_MPI
  if (active_ && size_ > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
}

namespace detail {

// ---------------------------------------------------------------------------------------------
// Comm

#ifdef ICETRAJ_HAVE_MPI

struct Comm::Sends {
  std::vector<MPI_Request> requests;
  std::vector<std::unique_ptr<std::vector<char>>> buffers;
  /// Frees the buffers of sends that completed.
  void reap() {
    std::size_t k = 0;
    for (std::size_t i = 0; i < requests.size(); ++i) {
      int done = 0;
      MPI_Test(&requests[i], &done, MPI_STATUS_IGNORE);
      if (!done) {
        requests[k] = requests[i];
        buffers[k] = std::move(buffers[i]);
        ++k;
      }
    }
    requests.resize(k);
    buffers.resize(k);
  }
};

namespace {
Pending pendingOf(const MPI_Status& st) {
  Pending p{st.MPI_SOURCE, st.MPI_TAG, 0};
  MPI_Get_count(&st, MPI_BYTE, &p.bytes);
  return p;
}
}  // namespace

Comm::Comm(bool want) : sends_(std::make_unique<Sends>()) {
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  if (want && init && !fin) {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
}

// Normally no send is left here (waitAll); after an exception the run ends with MPI_Abort anyway.
Comm::~Comm() = default;

void Comm::bcast(void* data, int bytes) { MPI_Bcast(data, bytes, MPI_BYTE, 0, MPI_COMM_WORLD); }

void Comm::bcast(std::string& s) {
  std::int64_t len = static_cast<std::int64_t>(s.size());
  bcast(&len, sizeof len);
  s.resize(static_cast<std::size_t>(len));
  if (len) bcast(s.data(), static_cast<int>(len));
}

void Comm::isend(std::vector<char> buf, int dest, int tag) {
  sends_->buffers.push_back(std::make_unique<std::vector<char>>(std::move(buf)));
  sends_->requests.emplace_back();
  MPI_Isend(sends_->buffers.back()->data(), static_cast<int>(sends_->buffers.back()->size()), MPI_BYTE, dest, tag,
            MPI_COMM_WORLD, &sends_->requests.back());
  sends_->reap();
}

bool Comm::iprobe(int source, int tag, Pending& p) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &st);
  if (flag) p = pendingOf(st);
  return flag != 0;
}

Pending Comm::probe(int source, int tag) {
  MPI_Status st;
  MPI_Probe(source, tag, MPI_COMM_WORLD, &st);
  return pendingOf(st);
}

std::vector<char> Comm::recv(const Pending& p) {
  std::vector<char> b(static_cast<std::size_t>(p.bytes));
  MPI_Recv(b.data(), p.bytes, MPI_BYTE, p.source, p.tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return b;
}

void Comm::waitAll() {
  auto& r = sends_->requests;
  if (!r.empty()) MPI_Waitall(static_cast<int>(r.size()), r.data(), MPI_STATUSES_IGNORE);
  r.clear();
  sends_->buffers.clear();
}

std::int64_t Comm::sumToRoot(std::int64_t x) {
  std::int64_t total = 0;
  MPI_Reduce(&x, &total, 1, MPI_INT64_T, MPI_SUM, 0, MPI_COMM_WORLD);
  return total;
}

int Comm::anySource() { return MPI_ANY_SOURCE; }
int Comm::anyTag() { return MPI_ANY_TAG; }

#else  // a single process: on() is false, and nothing below is called

struct Comm::Sends {};
Comm::Comm(bool) {}
Comm::~Comm() = default;
void Comm::bcast(void*, int) {}
void Comm::bcast(std::string&) {}
void Comm::isend(std::vector<char>, int, int) {}
bool Comm::iprobe(int, int, Pending&) { return false; }
Pending Comm::probe(int, int) { return {}; }
std::vector<char> Comm::recv(const Pending&) { return {}; }
void Comm::waitAll() {}
std::int64_t Comm::sumToRoot(std::int64_t x) { return x; }
int Comm::anySource() { return -1; }
int Comm::anyTag() { return -1; }

#endif

// ---------------------------------------------------------------------------------------------
// Messages: int64 chunk index, int64 row count, then each row; a stop: the int64 limit.

namespace {

class ByteWriter {
 public:
  template <class T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    buf.insert(buf.end(), p, p + sizeof(T));
  }
  std::vector<char> buf;
};

class ByteReader {
 public:
  explicit ByteReader(const std::vector<char>& b) : b_(b) {}
  template <class T>
  T get() {
    ICETRAJ_CHECK(pos_ + sizeof(T) <= b_.size(), "truncated chunk message");
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }

 private:
  const std::vector<char>& b_;
  std::size_t pos_ = 0;
};

void putRow(ByteWriter& w, const SampleResult& r) {
  w.put(r.sample);
  w.put(static_cast<std::uint32_t>(r.varied.size()));
  for (double x : r.varied) w.put(x);
  w.put(static_cast<std::uint8_t>(r.status));
  for (double x : {r.t, r.position[0], r.position[1], r.position[2], r.velocity[0], r.velocity[1], r.velocity[2],
                   r.speed_rel, r.kinetic_energy, r.mass})
    w.put(x);
  w.put(static_cast<std::uint32_t>(r.hits.size()));
  for (auto h : r.hits) w.put(h);
  w.put(static_cast<std::uint32_t>(r.criteria.size()));
  for (auto h : r.criteria) w.put(h);
  w.put(static_cast<std::uint32_t>(r.release.size()));
  for (double x : r.release) w.put(x);
  w.put(static_cast<std::uint32_t>(r.reason.size()));
  w.buf.insert(w.buf.end(), r.reason.begin(), r.reason.end());
}

SampleResult getRow(ByteReader& r) {
  SampleResult s;
  s.sample = r.get<std::int64_t>();
  s.varied.resize(r.get<std::uint32_t>());
  for (double& x : s.varied) x = r.get<double>();
  s.status = static_cast<kernel::Status>(r.get<std::uint8_t>());
  s.t = r.get<double>();
  for (double& x : s.position) x = r.get<double>();
  for (double& x : s.velocity) x = r.get<double>();
  s.speed_rel = r.get<double>();
  s.kinetic_energy = r.get<double>();
  s.mass = r.get<double>();
  s.hits.resize(r.get<std::uint32_t>());
  for (auto& h : s.hits) h = r.get<std::uint8_t>();
  s.criteria.resize(r.get<std::uint32_t>());
  for (auto& h : s.criteria) h = r.get<std::uint8_t>();
  s.release.resize(r.get<std::uint32_t>());
  for (double& x : s.release) x = r.get<double>();
  s.reason.resize(r.get<std::uint32_t>());
  for (char& ch : s.reason) ch = r.get<char>();
  return s;
}

}  // namespace

std::vector<char> packChunk(std::int64_t q, std::span<const SampleResult> rows) {
  ByteWriter w;
  w.put(q);
  w.put(static_cast<std::int64_t>(rows.size()));
  for (const SampleResult& r : rows) putRow(w, r);
  return std::move(w.buf);
}

std::int64_t chunkOf(const std::vector<char>& message) { return ByteReader(message).get<std::int64_t>(); }

std::int64_t unpackChunk(const std::vector<char>& message, std::vector<SampleResult>& rows) {
  ByteReader r(message);
  r.get<std::int64_t>();  // the chunk index
  const auto count = r.get<std::int64_t>();
  for (std::int64_t k = 0; k < count; ++k) {
    SampleResult s = getRow(r);
    ICETRAJ_CHECK(s.sample >= 0 && static_cast<std::size_t>(s.sample) < rows.size(), "chunk message: bad sample");
    rows[static_cast<std::size_t>(s.sample)] = std::move(s);
  }
  return count;
}

std::vector<char> packLimit(std::int64_t limit) {
  ByteWriter w;
  w.put(limit);
  return std::move(w.buf);
}

std::int64_t unpackLimit(const std::vector<char>& message) { return ByteReader(message).get<std::int64_t>(); }

}  // namespace detail
}  // namespace icetraj::io

#include "sweep_commands.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <csignal>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#ifdef STYLEWALK_MPI
#define OMPI_SKIP_MPICXX 1  // the C API only (the C++ bindings need their own library)
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

#include "cli_checks.hpp"
#include "walk_process.hpp"
#include "stylewalk/io/Config.hpp"
#include "stylewalk/io/Files.hpp"
#include "stylewalk/io/Plot.hpp"
#include "stylewalk/walking/Walking.hpp"


namespace stylewalk::apps {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// One walk with one push: a force on the grid, in one mode, direction and phase.
struct Case {
  std::string mode;
  double direction = 0, t = 0, force = 0;
  int phase = 0;
  std::string id() const {
    std::ostringstream s;
    s << mode << "_d" << std::lround(direction) << "_p" << phase << "_f" << std::lround(force);
    return s.str();
  }
};

// The largest force of a cell below which every tested force was survived (outcomes are not monotone in the
// force: a single bisection answer would be fragile).
struct Cell {
  std::string mode;
  double direction = 0, t = 0;
  int phase = 0;
  double max_force = 0;
};

// MPI when the process is one rank of several (mpirun, srun), else one process alone. Its functions are taken
// from libmpi itself (dlsym on the library found at build time): the sequential MUMPS that Ipopt links defines
// dummy MPI_Init and MPI_Comm_rank, which would otherwise win.
//
// The cells are a shared queue: every walk slot of every rank takes the next cell when it is free. Rank 0 holds
// the counter; its own slots take from it directly, and a dispatcher thread answers the other ranks' slots (one
// request, one reply, under a lock per rank, so each reply reaches the slot that asked). That needs
// MPI_THREAD_MULTIPLE; where the library does not give it, cell i goes to rank i % ranks instead.
class Mpi {
 public:
  Mpi() {
#ifdef STYLEWALK_MPI
    if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMIX_RANK") && !std::getenv("PMI_RANK")) return;
    if (!(lib_ = dlopen(STYLEWALK_MPI_LIBRARY, RTLD_NOW))) {
      throw std::runtime_error(std::string("sweep: cannot open the MPI library ") + STYLEWALK_MPI_LIBRARY);
    }
    int provided = 0;
    fn<decltype(&MPI_Init_thread)>("MPI_Init_thread")(nullptr, nullptr, MPI_THREAD_MULTIPLE, &provided);
    fn<decltype(&MPI_Comm_rank)>("MPI_Comm_rank")(MPI_COMM_WORLD, &rank_);
    fn<decltype(&MPI_Comm_size)>("MPI_Comm_size")(MPI_COMM_WORLD, &size_);
    shared_queue_ = provided >= MPI_THREAD_MULTIPLE;
#endif
  }
  ~Mpi() {
#ifdef STYLEWALK_MPI
    if (dispatcher_.joinable()) dispatcher_.join();
    if (lib_) fn<decltype(&MPI_Finalize)>("MPI_Finalize")();
#endif
  }
  Mpi(const Mpi&) = delete;
  Mpi& operator=(const Mpi&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  std::string of() const { return size_ > 1 ? " (rank " + std::to_string(rank_) + " of " + std::to_string(size_) + ")" : ""; }
  // rank 0's phase times and gait cycle to every rank (empty: rank 0 failed)
  void broadcast([[maybe_unused]] std::vector<double>& times, [[maybe_unused]] std::pair<double, double>& cycle) {
#ifdef STYLEWALK_MPI
    if (!lib_) return;
    const auto bcast = fn<decltype(&MPI_Bcast)>("MPI_Bcast");
    int n = static_cast<int>(times.size());
    bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
    times.resize(static_cast<size_t>(n));
    double c[2] = {cycle.first, cycle.second};
    if (n > 0) bcast(times.data(), n, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    bcast(c, 2, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    cycle = {c[0], c[1]};
#endif
  }
  // The queue of cells 0 .. n-1; `slots`: this rank's walk slots (each takes until it gets -1, then leaves()).
  void startQueue(size_t n, int slots) {
    cells_ = static_cast<long>(n);
#ifdef STYLEWALK_MPI
    if (!lib_ || !shared_queue_) return;
    double remote[1] = {rank_ == 0 ? 0.0 : static_cast<double>(slots)};
    sumToRoot(remote, 1);
    if (rank_ == 0) dispatcher_ = std::thread([this, r = static_cast<int>(remote[0])] { dispatch(r); });
#else
    (void)slots;
#endif
  }
  // The next cell for one slot, or -1 when none is left.
  long take() {
#ifdef STYLEWALK_MPI
    if (lib_ && shared_queue_ && rank_ != 0) return request(1);
    if (lib_ && !shared_queue_) {  // this rank's share: cells rank, rank + size, ...
      const long i = rank_ + size_ * next_++;
      return i < cells_ ? i : -1;
    }
#endif
    const long i = next_++;
    return i < cells_ ? i : -1;
  }
  // A slot that will take no more (the queue ran out, or it failed): the dispatcher stops after every slot left.
  void leave() {
#ifdef STYLEWALK_MPI
    if (lib_ && shared_queue_ && rank_ != 0) request(0);
#endif
  }
  void sumToRoot(std::vector<double>& v) { sumToRoot(v.data(), static_cast<int>(v.size())); }
  void sumToRoot([[maybe_unused]] double* v, [[maybe_unused]] int n) {
#ifdef STYLEWALK_MPI
    if (!lib_) return;
    std::vector<double> sum(static_cast<size_t>(n));
    fn<decltype(&MPI_Reduce)>("MPI_Reduce")(v, sum.data(), n, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
    if (rank_ == 0) std::copy(sum.begin(), sum.end(), v);
#endif
  }

 private:
  template <class F>
  F fn(const char* name) const {
    const auto f = reinterpret_cast<F>(dlsym(lib_, name));
    if (!f) throw std::runtime_error(std::string("sweep: the MPI library has no ") + name);
    return f;
  }
#ifdef STYLEWALK_MPI
  static constexpr int kRequestTag = 1, kReplyTag = 2;
  // rank 0: answers the other ranks' requests (1: a cell, 0: leaving) until all `remote_slots` have left
  void dispatch(int remote_slots) {
    const auto recv = fn<decltype(&MPI_Recv)>("MPI_Recv");
    const auto send = fn<decltype(&MPI_Send)>("MPI_Send");
    while (remote_slots > 0) {
      int want = 0;
      MPI_Status status;
      recv(&want, 1, MPI_INT, MPI_ANY_SOURCE, kRequestTag, MPI_COMM_WORLD, &status);
      if (want == 0) {
        --remote_slots;
        continue;
      }
      const long i = next_++;
      int reply = i < cells_ ? static_cast<int>(i) : -1;
      send(&reply, 1, MPI_INT, status.MPI_SOURCE, kReplyTag, MPI_COMM_WORLD);
    }
  }
  long request(int want) {
    std::lock_guard lock(request_mutex_);
    fn<decltype(&MPI_Send)>("MPI_Send")(&want, 1, MPI_INT, 0, kRequestTag, MPI_COMM_WORLD);
    if (want == 0) return -1;
    int reply = -1;
    fn<decltype(&MPI_Recv)>("MPI_Recv")(&reply, 1, MPI_INT, 0, kReplyTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return reply;
  }
  std::thread dispatcher_;
  std::mutex request_mutex_;
  bool shared_queue_ = false;
#endif
  void* lib_ = nullptr;
  int rank_ = 0, size_ = 1;
  long cells_ = 0;
  std::atomic<long> next_{0};
};

class Sweep {
 public:
  explicit Sweep(const SweepCommand::Args& a) : a_(a), out_(a.out), cases_(out_ / "cases") {}

  // One process, or one MPI rank of several (`mpirun -np N stylewalk sweep ...`): rank 0 runs the reference walk
  // and writes the outputs; every rank's --jobs walk slots take cells from the shared queue (class Mpi).
  int run() {
    endWalksOnSignal();
    io::ensureDirectory(cases_);
    const auto wall0 = std::chrono::steady_clock::now();
    std::vector<double> times;
    std::string error;
    if (mpi_.rank() == 0) {
      try {
        times = phaseTimes();
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    mpi_.broadcast(times, cycle_);
    if (times.empty()) {
      if (mpi_.rank() == 0) throw io::InputError(error);
      return 2;
    }
    std::vector<Cell> cells;
    for (const auto& mode : a_.modes)
      for (double d : a_.directions)
        for (int p = 0; p < a_.phases; ++p) cells.push_back({mode, d, times[p], p, 0.0});
    const int jobs = a_.jobs > 0 ? a_.jobs : std::max(1u, std::thread::hardware_concurrency());
    mpi_.startQueue(cells.size(), jobs);
    std::vector<size_t> mine;  // the cells this rank solved
    std::mutex m;
    std::atomic<bool> failed{false};
    auto work = [&](int slot) {
      for (long i; !failed && (i = mpi_.take()) >= 0;) {
        try {
          solveCell(cells[static_cast<size_t>(i)], slot);
        } catch (const std::exception& e) {
          std::lock_guard lock(m);
          if (error.empty()) error = e.what();
          failed = true;
        }
        std::lock_guard lock(m);
        mine.push_back(static_cast<size_t>(i));
        std::cerr << "sweep: " << ++done_ << " cells done here, of " << cells.size() << mpi_.of() << "\r" << std::flush;
      }
      mpi_.leave();
    };
    std::vector<std::thread> pool;
    for (int j = 0; j < jobs; ++j) pool.emplace_back(work, j);
    for (auto& t : pool) t.join();
    std::cerr << "\n";
    // every rank's cells (and its counts, and whether it failed) to rank 0
    std::vector<double> forces(cells.size(), 0.0);
    for (size_t i : mine) forces[i] = cells[i].max_force;
    double counts[3] = {static_cast<double>(ran_), static_cast<double>(reused_), error.empty() ? 0.0 : 1.0};
    mpi_.sumToRoot(forces), mpi_.sumToRoot(counts, 3);
    if (!error.empty()) throw std::runtime_error(error);
    if (counts[2] > 0) throw std::runtime_error("sweep: another rank failed (see its output)");
    if (mpi_.rank() != 0) return 0;
    for (size_t i = 0; i < cells.size(); ++i) cells[i].max_force = forces[i];
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    writeOutputs(cells, wall);
    std::cout << "sweep: " << cells.size() << " cells, " << counts[0] << " walks run, " << counts[1]
              << " reused from an earlier run" << mpi_.of() << ", " << std::fixed << std::setprecision(0) << wall
              << " s; " << (out_ / "sweep.csv").string() << ", map.png, report.md\n";
    return 0;
  }

 private:
  std::vector<std::string> walkArgs(const std::string& mode, double duration, const fs::path& dir) const {
    std::vector<std::string> args = {"--adjust", mode, "--duration", argNumber(duration), "--out", dir.string(),
                                     "--log-rate", "1", "--quiet", "--no-report"};
    if (!a_.scenario.empty()) args.insert(args.begin(), {"--config", a_.scenario});
    return args;
  }

  // N equally spaced moments of the first whole gait cycle (left touchdown to left touchdown) after the walk is
  // steady, read from a walk without push (in the first mode that adjusts, which keeps walking).
  std::vector<double> phaseTimes() {
    const fs::path ref = out_ / "reference";
    const auto adjusting = std::find_if(a_.modes.begin(), a_.modes.end(), [](const auto& m) { return m != "none"; });
    const std::string mode = adjusting != a_.modes.end() ? *adjusting : a_.modes.front();
    if (!fs::exists(ref / "summary.json")) {
      const double duration = a_.steady + 6;
      if (runWalk(exe_, walkArgs(mode, duration, ref), ref, 0) != 0) {
        throw io::InputError("sweep: the reference walk failed; see " + (ref / "walk.txt").string());
      }
    }
    const Json s = Json::parse(std::ifstream(ref / "summary.json"));
    std::vector<double> left;
    for (const auto& f : s.at("footsteps"))
      if (f.at("foot") == "left" && !f.at("t_on").is_null() && f.at("t_on").get<double>() >= a_.steady)
        left.push_back(f.at("t_on").get<double>());
    std::sort(left.begin(), left.end());
    if (left.size() < 2 || s.at("fell").get<bool>()) {
      throw io::InputError("sweep: the reference walk (" + mode + ", " + ref.string() +
                           ") has no whole gait cycle after --steady " + argNumber(a_.steady) + " s");
    }
    cycle_ = {left[0], left[1]};
    std::vector<double> t;
    for (int p = 0; p < a_.phases; ++p) t.push_back(left[0] + (left[1] - left[0]) * p / a_.phases);
    return t;
  }

  bool survived(const Case& c, int slot) {
    const fs::path result = cases_ / (c.id() + ".json");
    if (fs::exists(result)) {
      ++reused_;
      return Json::parse(std::ifstream(result)).at("survived").get<bool>();
    }
    const fs::path dir = cases_ / c.id();
    std::vector<std::string> args = walkArgs(c.mode, c.t + a_.push_duration + 10.0, dir);
    args.push_back("--push");
    args.push_back("t=" + argNumber(c.t) + ",f=" + argNumber(c.force) + ",dur=" + argNumber(a_.push_duration) +
                   ",dir=" + argNumber(c.direction) + ",body=" + a_.body);
    const int rc = runWalk(exe_, args, dir, slot);
    if (rc != 0) throw std::runtime_error("sweep: case " + c.id() + " exited " + std::to_string(rc) +
                                          "; see " + (dir / "walk.txt").string());
    const Json s = Json::parse(std::ifstream(dir / "summary.json"));
    const Json& push = s.at("pushes").back();  // ours comes after the scenario's own
    const Json r = {{"mode", c.mode}, {"direction_deg", c.direction}, {"phase", c.phase}, {"t_s", c.t},
                    {"force_n", c.force}, {"survived", push.at("survived")}, {"fell", s.at("fell")},
                    {"fall_time_s", s.at("fall_time_s")}};
    io::writeFileAtomically(result, r.dump(2) + "\n");
    fs::remove_all(dir);
    ++ran_;
    return r.at("survived").get<bool>();
  }

  void solveCell(Cell& cell, int slot) {
    for (double f = a_.force_step; f <= a_.max_force + 1e-9; f += a_.force_step) {
      if (!survived({cell.mode, cell.direction, cell.t, f, cell.phase}, slot)) return;
      cell.max_force = f;
    }
  }

  void writeOutputs(const std::vector<Cell>& cells, double wall) const {
    std::ostringstream csv;
    csv << "mode,direction_deg,phase,t_s,max_force_n,impulse_ns\n";
    for (const auto& c : cells)
      csv << c.mode << "," << argNumber(c.direction) << "," << c.phase << "," << argNumber(c.t) << ","
          << argNumber(c.max_force) << "," << argNumber(c.max_force * a_.push_duration) << "\n";
    io::writeFileAtomically(out_ / "sweep.csv", csv.str());
    writeMap(cells);
    writeReport(cells, wall);
  }

  // Per mode and direction: the smallest and the largest impulse over the phases.
  std::pair<double, double> range(const std::vector<Cell>& cells, const std::string& mode, double d) const {
    double lo = 1e300, hi = 0;
    for (const auto& c : cells)
      if (c.mode == mode && c.direction == d) lo = std::min(lo, c.max_force), hi = std::max(hi, c.max_force);
    return {lo * a_.push_duration, hi * a_.push_duration};
  }

  void writeMap(const std::vector<Cell>& cells) const {
    std::vector<io::PlotSeries> series;
    const double r_max = a_.max_force * a_.push_duration;
    for (double ring : {0.5 * r_max, r_max}) {  // the polar grid; also makes both axes span +-r_max
      io::PlotSeries g;
      g.auto_color = false, g.color = {200, 200, 200}, g.thickness = 1;
      for (int k = 0; k <= 72; ++k) g.x.push_back(ring * std::cos(k * M_PI / 36)), g.y.push_back(ring * std::sin(k * M_PI / 36));
      series.push_back(g);
    }
    for (size_t m = 0; m < a_.modes.size(); ++m) {
      io::PlotSeries lo, hi;
      lo.label = a_.modes[m] + ": min over phases", hi.label = a_.modes[m] + ": max";
      lo.auto_color = hi.auto_color = false;
      lo.color = hi.color = io::plotColor(static_cast<int>(m));
      lo.thickness = 4, hi.thickness = 1;
      for (size_t k = 0; k <= a_.directions.size(); ++k) {
        const double d = a_.directions[k % a_.directions.size()], th = d * M_PI / 180;
        const auto [l, h] = range(cells, a_.modes[m], d);
        lo.x.push_back(l * std::cos(th)), lo.y.push_back(l * std::sin(th));
        hi.x.push_back(h * std::cos(th)), hi.y.push_back(h * std::sin(th));
      }
      series.push_back(lo), series.push_back(hi);
    }
    io::PlotOptions o;
    o.title = "largest impulse survived, N s (" + argNumber(a_.push_duration) + " s on " + a_.body + ")";
    o.x_label = "forward, N s", o.y_label = "left, N s";
    o.width = 800, o.height = 800;
    io::writeLinePlot(out_ / "map.png", series, o);
  }

  void writeReport(const std::vector<Cell>& cells, double wall) const {
    std::ostringstream r;
    r << "# Push-recovery map\n\n";
    r << "Scenario `" << (a_.scenario.empty() ? "walk defaults" : a_.scenario) << "`; pushes of " << argNumber(a_.push_duration)
      << " s on `" << a_.body << "`; forces " << argNumber(a_.force_step) << " to " << argNumber(a_.max_force) << " N in steps of "
      << argNumber(a_.force_step) << " N; " << a_.phases << " phases of the gait cycle " << argNumber(cycle_.first) << "–"
      << argNumber(cycle_.second) << " s. A cell's figure is the largest force below which every tested force was "
      << "survived (no fall within 10 s of the push's end). " << cells.size() << " cells, " << std::fixed
      << std::setprecision(0) << wall << " s wall.\n\n![map](map.png)\n\n";
    r << "Smallest / largest impulse over the phases, N s:\n\n| mode |";
    for (double d : a_.directions) r << " " << argNumber(d) << "° |";
    r << " cells ≥ 68 N |\n|---|";
    for (size_t i = 0; i <= a_.directions.size(); ++i) r << "---|";
    r << "\n";
    for (const auto& mode : a_.modes) {
      r << "| " << mode << " |";
      for (double d : a_.directions) {
        const auto [lo, hi] = range(cells, mode, d);
        r << " " << std::setprecision(1) << lo << " / " << hi << " |";
      }
      int n = 0, strong = 0;
      for (const auto& c : cells)
        if (c.mode == mode) ++n, strong += c.max_force >= 68;
      r << " " << strong << " of " << n << " |\n";
    }
    r << "\nPer cell: `sweep.csv`; per walk: `cases/*.json`.\n";
    io::writeFileAtomically(out_ / "report.md", r.str());
  }

  SweepCommand::Args a_;
  Mpi mpi_;
  std::string exe_ = selfExecutable();  // the walks' executable
  fs::path out_, cases_;
  std::pair<double, double> cycle_{0, 0};
  std::atomic<long> ran_{0}, reused_{0};
  long done_ = 0;
};

}  // namespace

SweepCommand::SweepCommand(CLI::App& app) {
  cmd_ = app.add_subcommand("sweep", "the push-recovery map: the largest push survived per mode, direction and gait phase");
  auto* c = cmd_;
  c->add_option("--out", a_.out, "output folder: sweep.csv, map.png, report.md, cases/ (reused by a rerun)")->required();
  c->add_option("--scenario", a_.scenario, "walk configuration (default: walk's defaults, the scripted plan)")
      ->check(CLI::ExistingFile);
  c->add_option("--adjust", a_.modes, "modes, comma-separated: none, rhp, mpc, timing")
      ->delimiter(',')
      ->check(CLI::IsMember(walking::adjustModeNames()));
  c->add_option("--directions", a_.directions, "push directions, deg, comma-separated (0 = forward, 90 = left)")
      ->delimiter(',')
      ->check(kFinite & CLI::Range(-360.0, 360.0));
  c->add_option("--phases", a_.phases, "moments of one gait cycle, equally spaced")->check(CLI::Range(1, 100));
  c->add_option("--push-duration", a_.push_duration, "s")->check(kFinite & CLI::Range(0.01, 2.0));
  c->add_option("--max-force", a_.max_force, "N, the grid's top")->check(kFinite & CLI::Range(1.0, 2000.0));
  c->add_option("--force-step", a_.force_step, "N, the grid's step")->check(kFinite & CLI::Range(1.0, 1000.0));
  c->add_option("--steady", a_.steady, "s: the gait cycle starts at the first left touchdown after this")
      ->check(kFinite & CLI::Range(0.0, 3600.0));
  c->add_option("--body", a_.body, "pushed body");
  c->add_option("--jobs", a_.jobs, "walks run at once (0: the core count)")->check(CLI::Range(0, kMaxWalkSlots));
}

std::optional<int> SweepCommand::run() const {
  if (!cmd_->parsed()) return std::nullopt;
  if (a_.force_step > a_.max_force) throw io::InputError("sweep: --force-step is larger than --max-force");
  return Sweep(a_).run();
}

}  // namespace stylewalk::apps

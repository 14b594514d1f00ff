#include "optim/run/mpi_pool.h"

#include <mpi.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <future>
#include <iostream>
#include <list>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/checksum.h"
#include "optim/run/interrupt.h"
#include "optim/run/pool_reply.h"
#include "optim/run/run_record.h"
#include "optim/run/runner.h"
#include "wormtune/config_yaml.h"

namespace wormtune {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// kAbandon: a signal asked rank 0 to stop; the rank abandons its batch's running runs (as
// rank 0's threads do) and sends back the finished ones.
enum Tag : int { kHello = 1, kBatch, kResult, kStop, kAbandon };

// How long rank 0 waits for each rank's first message after MPI_Init (which every rank has
// passed through by then): long enough for a loaded node, short beside a job.
constexpr std::chrono::seconds kHelloWait{60};
// What rank 0 adds to a batch's time limit before it gives up on the rank: the rank's own
// report of a late run comes at the run's next simulated second.
constexpr std::chrono::seconds kReportGrace{5};

// What mpirun (Open MPI), srun (PMIx or PMI-2) and MPICH's launchers put in a rank's environment.
bool started_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

void check(int code, const std::string& what) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw std::runtime_error(std::string("MPI ") + what + ": " + std::string(text, static_cast<std::size_t>(length)));
}

void check_size(const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() > kMaxMessageBytes) throw std::runtime_error("MPI message over 2 GiB");
}

// Messages are CBOR: numbers keep their exact bits, strings their bytes.
void send(int to, int tag, const std::vector<std::uint8_t>& bytes) {
  check_size(bytes);
  check(MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD), "send");
}

void send(int to, int tag, const json& message) { send(to, tag, json::to_cbor(message)); }

json receive(const MPI_Status& probed) {
  const std::string what = "receive from rank " + std::to_string(probed.MPI_SOURCE);
  int count = 0;
  check(MPI_Get_count(&probed, MPI_BYTE, &count), what);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(count));
  check(MPI_Recv(bytes.data(), count, MPI_BYTE, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
        what);
  try {
    return json::from_cbor(bytes);
  } catch (const json::exception& e) {
    throw std::runtime_error("MPI " + what + ": a message that is not whole (" + e.what() + ")");
  }
}

// Whether a message waits. Ranks poll, sleeping between looks, rather than block: Open
// MPI's blocking calls spin, and an idle rank should leave its core to the simulations.
bool waiting(int source, int tag, MPI_Status& status) {
  int flag = 0;
  check(MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &status), "probe");
  return flag != 0;
}

// Sleeps from 50 us up to 2 ms while nothing happens: a reply is seen within 2 ms of a
// run of 25 ms or more.
class Backoff {
 public:
  void wait() {
    std::this_thread::sleep_for(pause_);
    pause_ = std::min(pause_ * 2, std::chrono::microseconds(2000));
  }
  void reset() { pause_ = std::chrono::microseconds(50); }

 private:
  std::chrono::microseconds pause_{50};
};

// The checksum of the gait controller D follows (every number it read from its file, bit
// for bit). The config's YAML names the file only, and the gait is up to a megabyte: a
// rank checks that its own copy holds rank 0's gait rather than receive it.
std::string gait_checksum(const GaitReference& gait) {
  std::string bytes;
  const auto add = [&bytes](const auto& values) {
    bytes.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof values[0]);
  };
  add(std::vector<double>{gait.period_s});
  for (const auto* table : {&gait.length_m, &gait.force_N, &gait.normal_N, &gait.tangential_N}) {
    for (const std::vector<double>& row : *table) add(row);
  }
  for (const std::vector<char>& row : gait.contact) add(row);
  add(gait.start);
  return checksum(bytes);
}

json encode(std::size_t index, const RunSpec& spec) {
  const ControllerConfig& controller = spec.config.controller;
  json m = {{"i", index},        {"name", spec.name},           {"title", spec.title},
            {"yaml", to_yaml(spec.config)}, {"forces", controller.playback.forces}, {"start", controller.playback.start},
            {"keep", spec.keep_run}, {"context", spec.context}};
  if (!controller.gait_follower.file.empty()) m["gait"] = gait_checksum(controller.gait_follower.gait);
  return m;
}

// The run rank 0 sent. A playback's table and start state are read again from the shared
// file system (the config names them by absolute paths) and then replaced by rank 0's own,
// bit for bit; a gait must be the one rank 0 read (its checksum); the text must give the
// same config back, or the outputs would differ.
RunSpec decode_spec(const json& m) {
  RunSpec spec{.name = m.at("name"), .title = m.at("title"), .config = {}, .keep_run = m.at("keep"), .context = m.at("context")};
  const std::string yaml = m.at("yaml");
  spec.config = parse_config(yaml, "rank 0's run " + spec.name);
  spec.config.controller.playback.forces = m.at("forces").get<std::vector<std::vector<double>>>();
  spec.config.controller.playback.start = m.at("start").get<std::vector<double>>();
  if (to_yaml(spec.config) != yaml) throw std::runtime_error("run " + spec.name + ": its config does not round-trip");
  if (const GaitFollowerConfig& d = spec.config.controller.gait_follower; m.contains("gait")) {
    const std::string here = gait_checksum(d.gait), there = m["gait"];
    if (here != there) {
      throw std::runtime_error("its controller.gait_follower.file " + d.file + " holds another gait here than on rank 0 (checksum " +
                               here + ", rank 0's " + there + "): every rank must read the same gait file");
    }
  }
  return spec;
}

json encode(std::size_t index, const ComputedRun& run) {
  json files = json::array();
  for (const auto& [name, contents] : run.files) files.push_back({name, contents ? json(*contents) : json()});
  return {{"i", index}, {"summary", run.summary}, {"error", run.error ? json(*run.error) : json()}, {"files", files},
          {"wall_time_s", run.wall_time_s}, {"run", run.run ? run_to_json(*run.run) : json()}};
}

ComputedRun decode_run(const json& m) {
  ComputedRun run{.summary = m.at("summary"), .error = std::nullopt, .files = {},
                  .wall_time_s = m.at("wall_time_s").get<double>(), .run = nullptr};
  if (const json& error = m.at("error"); !error.is_null()) run.error = error.get<std::string>();
  if (const json& record = m.at("run"); !record.is_null()) run.run = std::make_shared<const Run>(run_from_json(record));
  for (const json& file : m.at("files")) {
    const json& contents = file.at(1);
    run.files.emplace_back(file.at(0).get<std::string>(),
                           contents.is_null() ? std::nullopt : std::optional<std::string>(contents.get<std::string>()));
  }
  return run;
}

// The time `rounds` runs one after another may take; at most 1e9 s (31 years): rounds x a
// limit near its 1e9 s maximum overflows the clock's int64 nanoseconds (9.2e9 s) and puts the
// deadline in the past.
Clock::duration allowed(double rounds, double run_time_limit_s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::min(rounds * run_time_limit_s, 1e9)));
}

// compute_run's simulate, abandoning the run (Interrupted) at its next simulated second once
// abandon() says so: how a run past its time limit stops, on rank 0's threads and on a worker's.
template <class Abandon>
auto simulate_unless(Abandon abandon) {
  return [abandon](const Config& config, const SimulateOptions& options) {
    SimulateOptions limited = options;
    limited.progress = [abandon, progress = options.progress](double time) {
      if (progress) progress(time);
      if (abandon()) throw Interrupted();
    };
    return simulate(config, limited);
  };
}

// A worker's answer to a batch: the runs it finished ("interrupted" if a signal abandoned
// the others; "late": the index of a run past the batch's per-run time limit, which ended
// the others too), or why it could not simulate them ("fatal").
json simulate_batch(const json& message) {
  try {
    const bool write_files = message.at("write");
    const double limit_s = message.at("limit");
    const json& batch = message.at("runs");
    std::vector<json> results(batch.size());
    std::vector<std::exception_ptr> errors(batch.size());
    std::atomic<bool> abandoned{false}, late{false};
    std::mutex late_mutex;
    std::size_t late_run = 0;
    parallel_for(batch.size(), message.at("jobs").get<int>(), [&](std::size_t k) {
      try {
        stop_if_interrupted();  // none of the batch's runs starts after a signal
        if (late) return;
        const RunSpec spec = decode_spec(batch[k]);
        const auto deadline = Clock::now() + allowed(1, limit_s);
        const auto past_limit = [&, deadline] {
          if (!late && Clock::now() > deadline && !late.exchange(true)) {
            const std::lock_guard lock(late_mutex);
            late_run = batch[k].at("i").get<std::size_t>();
          }
          return late.load();
        };
        results[k] = encode(batch[k].at("i").get<std::size_t>(), compute_run(spec, write_files, simulate_unless(past_limit)));
      } catch (const Interrupted&) {
        if (!late) abandoned = true;
      } catch (...) {
        errors[k] = std::current_exception();
      }
    });
    for (const auto& error : errors) {
      if (error) std::rethrow_exception(error);
    }
    json finished = json::array();
    for (json& run : results) {
      if (!run.is_null()) finished.push_back(std::move(run));
    }
    json reply = {{"runs", std::move(finished)}, {"interrupted", abandoned.load()}};
    if (late) reply["late"] = late_run;
    return reply;
  } catch (const std::exception& e) {
    return {{"fatal", e.what()}};
  }
}

// For tests only (docs/cluster.md): WORMTUNE_TEST_WORKER_FAULT=freeze:N or garble:N makes
// a worker that has answered N batches stop itself (SIGSTOP: rank 0's next batch goes to a
// frozen rank, a freeze between batches that a signal from outside rarely hits), or answer
// the next one at once with a message cut short (which rank 0 cannot read).
// Unset: neither; anything else: an error at MPI's start.
struct TestFault {
  bool freeze = false, garble = false;
  long after = -1;
};
TestFault test_fault() {
  const char* text = std::getenv("WORMTUNE_TEST_WORKER_FAULT");
  TestFault fault;
  if (text == nullptr) return fault;
  char kind[8] = {};
  char rest = 0;
  if (std::sscanf(text, "%7[a-z]:%ld%c", kind, &fault.after, &rest) == 2 && fault.after >= 0) {
    fault.freeze = std::string(kind) == "freeze";
    fault.garble = std::string(kind) == "garble";
  }
  if (!fault.freeze && !fault.garble) {
    throw std::invalid_argument(std::string("WORMTUNE_TEST_WORKER_FAULT: expected freeze:N or garble:N (N >= 0), got '") +
                                text + "'");
  }
  return fault;
}

std::string host_name() {
  char name[256] = {};
  return ::gethostname(name, sizeof name - 1) == 0 ? std::string(name) : std::string("?");
}

}  // namespace

class MpiSession::State : public RunPool {
 public:
  bool started = false;  // MPI_Init ran
  // Whether every batch sent came back: after a fault (or an error) a rank may still be
  // simulating, or never answer again, and only an abort ends the job.
  bool clean = true;
  // The fault that ended the job: a solver that goes on after an error (NLopt's stages) gets
  // it again at once, without another batch or another error line.
  std::optional<std::string> fault;
  int rank = 0, size = 1;
  double run_time_limit_s = 600;  // set_run_time_limit: --run-time-limit, a job's run_time_limit_s
  struct Peer {
    long pid = 0;
    std::string host;
  };
  std::vector<Peer> peers;  // by rank
  // Rank 0's sends under way, each with its bytes (kept until it completes, or MPI ends): a
  // rank that died or froze never takes a batch beyond MPI's eager size, and a blocking send
  // would never come back to the checks that name it.
  struct Sending {
    int to;
    std::vector<std::uint8_t> bytes;
    MPI_Request request = MPI_REQUEST_NULL;
  };
  std::list<Sending> sending;
  void post(int to, int tag, const json& message) {
    std::vector<std::uint8_t> bytes = json::to_cbor(message);
    check_size(bytes);
    Sending& out = sending.emplace_back(Sending{to, std::move(bytes)});
    check(MPI_Isend(out.bytes.data(), static_cast<int>(out.bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD,
                    &out.request),
          "send to rank " + std::to_string(to));
  }
  // Lets the sends under way go on (MPI_Test) and forgets the finished ones.
  void progress() {
    std::erase_if(sending, [](Sending& out) {
      int flag = 0;
      check(MPI_Test(&out.request, &flag, MPI_STATUS_IGNORE), "send to rank " + std::to_string(out.to));
      return flag != 0;
    });
  }

  void compute(const std::vector<RunSpec>& runs, const std::vector<std::size_t>& todo, int jobs, bool write_files,
               const std::function<void(std::size_t, ComputedRun)>& done) override;
  int processes() const override { return size; }
  void set_run_time_limit(double seconds) override { run_time_limit_s = seconds; }

 private:
  std::string describe(int r) const {
    return "rank " + std::to_string(r) + " (pid " + std::to_string(peers[static_cast<std::size_t>(r)].pid) + " on " +
           peers[static_cast<std::size_t>(r)].host + ")";
  }
  // Whether rank r is known dead: it ran on this host and its process is gone or a zombie.
  // Seen at once, rank 0 says which run was lost before mpirun tears the job down.
  bool dead(int r) const {
    const Peer& p = peers[static_cast<std::size_t>(r)];
    if (p.host != peers[0].host) return false;
    std::ifstream stat("/proc/" + std::to_string(p.pid) + "/stat");
    std::string pid, name, state;
    if (!(stat >> pid >> name >> state)) return ::kill(static_cast<pid_t>(p.pid), 0) != 0 && errno == ESRCH;
    return state == "Z" || state == "X";
  }
};

void MpiSession::State::compute(const std::vector<RunSpec>& runs, const std::vector<std::size_t>& todo, int jobs,
                                bool write_files, const std::function<void(std::size_t, ComputedRun)>& done) {
  if (fault) throw MpiFault(*fault);
  jobs = std::max(jobs, 1);
  clean = false;     // until every batch is back
  std::mutex mutex;  // guards next and local_error
  std::mutex done_mutex;  // guards finished and the calls of done (which may write files)
  std::size_t next = 0, finished = 0;
  std::exception_ptr local_error;
  // The next runs of the list, up to `count` of them.
  const auto take = [&](std::size_t count) {
    const std::lock_guard lock(mutex);
    std::vector<std::size_t> chunk;
    for (; next < todo.size() && chunk.size() < count; ++next) chunk.push_back(todo[next]);
    return chunk;
  };
  const auto deliver = [&](std::size_t i, ComputedRun run) {
    const std::lock_guard lock(done_mutex);
    done(i, std::move(run));
    ++finished;
  };
  // Guided self-scheduling: a rank takes half its share of what is left, at least a run a
  // thread and at most 64; the last runs go out one by one, so that no rank waits long.
  const auto chunk_size = [&] {
    const std::size_t left = todo.size() - std::min(next, todo.size());
    const std::size_t share = (left + 2 * static_cast<std::size_t>(size) - 1) / (2 * static_cast<std::size_t>(size));
    return std::clamp<std::size_t>(share, static_cast<std::size_t>(jobs), 64 * static_cast<std::size_t>(jobs));
  };
  struct InFlight {
    std::vector<std::size_t> runs;
    Clock::time_point sent, deadline;
    bool abandoned = false;  // told to abandon its running runs (a signal)
  };
  std::map<int, InFlight> in_flight;
  const auto run_text = [&](std::size_t i) { return run_label(runs[i]); };
  // A batch's runs: the first few of a long one (a batch holds up to 64 a thread), a point's
  // runs together: "'base seed 1', 'base seed 2' (at controller.shc.gamma=2.3)".
  const auto titles = [&](const std::vector<std::size_t>& chunk) {
    constexpr std::size_t kNamed = 5;
    const std::size_t named = std::min(chunk.size(), kNamed);
    std::string list;
    for (std::size_t k = 0; k < named; ++k) {
      const RunSpec& run = runs[chunk[k]];
      const bool point_goes_on = k + 1 < named && runs[chunk[k + 1]].context == run.context;
      list += (k == 0 ? "" : ", ") + (point_goes_on ? "'" + run.title + "'" : run_label(run));
    }
    if (chunk.size() > kNamed) list += " and " + std::to_string(chunk.size() - kNamed) + " more";
    return list;
  };
  const auto limit_text = [&] {
    std::ostringstream limit;
    limit << run_time_limit_s;
    return "(a run may take " + limit.str() + " s: --run-time-limit, or the job's run_time_limit_s)";
  };
  // What each of rank 0's own threads simulates (guarded by mutex), since when, and whether
  // it ran past the limit: then it is abandoned at its next simulated second, as a signal
  // abandons it, and the job ends as for a late rank.
  struct LocalRun {
    std::optional<std::size_t> run;
    Clock::time_point started;
    std::atomic<bool> late{false};
  };
  std::vector<LocalRun> running(static_cast<std::size_t>(jobs));
  // Rank 0's own threads take a run at a time, once every other rank has its first batch
  // (so a job of fewer runs than ranks, as gait's one at a time, leaves rank 0). Declared
  // last: on a fault they finish the run they hold (stopping at the next) before the error
  // leaves.
  std::vector<std::jthread> local;
  // Ends the job (the session aborts it: other ranks may hold runs). The error comes out
  // first, whatever rank 0's own threads do; they abandon their runs at the next simulated
  // second, as a signal abandons them.
  const auto fail = [&](const std::string& message) {
    {
      const std::lock_guard lock(done_mutex);  // not inside a progress line of rank 0's threads
      std::cerr << "error: " + message + "; every finished result is kept: run the same command again to resume\n"
                << std::flush;
    }
    {
      const std::lock_guard lock(mutex);
      next = todo.size();
      for (LocalRun& here : running) here.late = true;
    }
    for (std::jthread& thread : local) thread.join();
    fault = message;
    throw MpiFault(message);
  };
  const auto start_local = [&] {
    for (std::size_t t = 0; t < running.size(); ++t) {
      local.emplace_back([&, t] {
        LocalRun& here = running[t];
        const auto simulate_here = simulate_unless([&here] { return here.late.load(); });
        for (auto chunk = take(1); !chunk.empty(); chunk = take(1)) {
          try {
            {
              const std::lock_guard lock(mutex);
              here.run = chunk.front();
              here.started = Clock::now();
            }
            ComputedRun computed = compute_run(runs[chunk.front()], write_files, simulate_here);
            {
              const std::lock_guard lock(mutex);
              here.run.reset();
            }
            deliver(chunk.front(), std::move(computed));
          } catch (const Interrupted&) {
            return;  // abandoned: the loop below collects the other ranks' finished runs
          } catch (...) {
            const std::lock_guard lock(mutex);
            if (!local_error) local_error = std::current_exception();
            next = todo.size();
          }
        }
      });
    }
  };

  Backoff backoff;
  try {
    for (;;) {
      // A signal (here, or on a rank that says so): no new batch, every rank abandons its
      // running runs and sends back its finished ones, so the job ends cleanly with every
      // finished run kept, as the threads end it.
      const bool stopping = interrupt_flag().load();
      {
        const std::lock_guard lock(mutex), done_lock(done_mutex);
        if (local_error || finished == todo.size() || (stopping && in_flight.empty())) break;
        if (stopping) next = todo.size();
      }
      for (auto& [r, batch] : in_flight) {
        if (stopping && !batch.abandoned) {
          post(r, kAbandon, json::object());
          batch.abandoned = true;
        }
      }
      bool busy = false;
      for (int r = 1; r < size; ++r) {
        if (in_flight.contains(r)) continue;
        std::vector<std::size_t> chunk = take(chunk_size());
        if (chunk.empty()) break;
        json batch = {{"jobs", jobs}, {"write", write_files}, {"limit", run_time_limit_s}, {"runs", json::array()}};
        for (const std::size_t i : chunk) batch["runs"].push_back(encode(i, runs[i]));
        post(r, kBatch, batch);
        const auto now = Clock::now();
        // The rank enforces the limit per run itself; this deadline is for a rank that died,
        // hung or lost its node, and leaves it time to report a late run.
        const double rounds = std::ceil(static_cast<double>(chunk.size()) / jobs);
        in_flight[r] = {std::move(chunk), now, now + allowed(rounds, run_time_limit_s) + kReportGrace};
        busy = true;
      }
      if (local.empty()) start_local();
      progress();
      MPI_Status status;
      if (waiting(MPI_ANY_SOURCE, kResult, status)) {
        const int r = status.MPI_SOURCE;
        const json reply = receive(status);
        if (reply.contains("fatal")) {
          const std::vector<std::size_t> chunk = std::move(in_flight[r].runs);
          in_flight.erase(r);
          fail(describe(r) + " could not simulate " + titles(chunk) + ": " + reply["fatal"].get<std::string>());
        }
        std::vector<std::size_t>& held = in_flight[r].runs;
        for (const json& run : reply.at("runs")) {
          const std::size_t i = run.at("i").get<std::size_t>();
          deliver(i, decode_run(run));
          held.erase(std::remove(held.begin(), held.end(), i), held.end());  // a fault names the others
        }
        if (!reply.value("more", false)) {  // the batch's last part (pool_reply.h)
          in_flight.erase(r);
          if (reply.contains("late")) {
            fail(describe(r) + " did not finish " + run_text(reply["late"].get<std::size_t>()) + " " + limit_text() +
                 ": the run is abandoned");
          }
          if (reply.value("interrupted", false)) interrupt_flag() = true;  // that rank's own signal stops the job
        }
        busy = true;
      }
      const auto now = Clock::now();
      for (const auto& [r, batch] : in_flight) {
        if (dead(r)) fail(describe(r) + " died while simulating " + titles(batch.runs));
        if (now > batch.deadline) {
          const std::chrono::duration<double> waited = now - batch.sent;
          fail(describe(r) + " returned none of " + titles(batch.runs) + " within " +
               std::to_string(static_cast<long>(waited.count())) + " s " + limit_text() +
               ": it died, hung or lost its node");
        }
      }
      // Checked after the other ranks: a run here started after their first batches went out.
      std::string late;
      {
        const std::lock_guard lock(mutex);
        for (LocalRun& here : running) {
          if (here.run && now > here.started + allowed(1, run_time_limit_s)) {
            here.late = true;
            late = run_text(*here.run);
            break;
          }
        }
      }
      if (!late.empty()) {
        fail(describe(0) + " did not finish " + late + " on its own thread " + limit_text() +
             ": the run is abandoned");
      }
      if (busy) {
        backoff.reset();
      } else {
        backoff.wait();
      }
    }
  } catch (const MpiFault&) {
    throw;
  } catch (const std::exception& e) {
    // An MPI call failed (a rank died under mpirun --enable-recovery), a reply cannot be read
    // (cut short), or rank 0 has no memory left: the job ends now, as at a fault, not once
    // rank 0's own threads have gone through the rest of the list.
    std::string held;
    for (const auto& [r, batch] : in_flight) held += "; " + describe(r) + " held " + titles(batch.runs);
    fail(e.what() + held);
  }
  for (std::jthread& thread : local) thread.join();
  if (local_error) std::rethrow_exception(local_error);
  clean = in_flight.empty();
  if (finished < todo.size()) throw Interrupted();  // the runs abandoned: a resume runs them
}

MpiSession::MpiSession(int& argc, char**& argv) : state_(std::make_unique<State>()) {
  State& s = *state_;
  if (!started_by_mpi()) return;
  int provided = 0;
  // Only the main thread calls MPI; the simulations run on other threads.
  if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    throw std::runtime_error("MPI_Init_thread failed");
  }
  s.started = true;
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  try {
    test_fault();
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << std::endl;
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  // PMPI_ names where Ipopt's sequential MUMPS (libmpiseq) defines MPI_ stubs that would
  // otherwise win the symbol lookup: MPI_Comm_rank, MPI_Init, MPI_Finalize, MPI_Wtime.
  PMPI_Comm_rank(MPI_COMM_WORLD, &s.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &s.size);
  const json hello = {{"pid", static_cast<long>(::getpid())}, {"host", host_name()}};
  if (s.rank > 0) {
    send(0, kHello, hello);
    return;
  }
  s.peers.resize(static_cast<std::size_t>(s.size));
  s.peers[0] = {hello["pid"], hello["host"]};
  // Polled, not probed: a rank that froze or died right after MPI_Init ends the job with
  // rank 0's error instead of a spin that never ends (there is nothing to keep yet).
  const auto until = Clock::now() + kHelloWait;
  Backoff backoff;
  for (int r = 1; r < s.size;) {
    MPI_Status status;
    if (waiting(r, kHello, status)) {
      const json peer = receive(status);
      s.peers[static_cast<std::size_t>(r)] = {peer["pid"], peer["host"]};
      ++r;
    } else if (Clock::now() > until) {
      std::cerr << "error: rank " << r << " of " << s.size << " did not report within "
                << std::chrono::duration_cast<std::chrono::seconds>(kHelloWait).count()
                << " s of MPI's start: it died, hung or lost its node" << std::endl;
      MPI_Abort(MPI_COMM_WORLD, 1);
    } else {
      backoff.wait();
    }
  }
  if (s.size > 1) set_run_pool(&s);
}

MpiSession::~MpiSession() {
  State& s = *state_;
  if (!s.started) return;
  if (s.rank == 0) {
    set_run_pool(nullptr);
    std::cerr.flush();
    if (!s.clean) MPI_Abort(MPI_COMM_WORLD, 1);
    try {
      for (State::Sending& out : s.sending) check(MPI_Wait(&out.request, MPI_STATUS_IGNORE), "send");
      for (int r = 1; r < s.size; ++r) send(r, kStop, json::object());
    } catch (const std::exception&) {
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
  }
  PMPI_Finalize();
}

int MpiSession::rank() const { return state_->rank; }
int MpiSession::size() const { return state_->size; }

int MpiSession::serve() {
  // A signal (mpirun passes its SIGINT or SIGTERM on to every rank as SIGTERM; Slurm signals
  // every task) abandons the running runs, as on rank 0, instead of killing the rank.
  catch_interrupts();
  const TestFault fault = test_fault();  // checked at MPI's start
  long answered = 0;
  Backoff backoff;
  for (;;) {
    if (fault.freeze && answered == fault.after) ::raise(SIGSTOP);  // before it takes the next batch
    MPI_Status status;
    if (!waiting(0, MPI_ANY_TAG, status)) {
      backoff.wait();
      continue;
    }
    backoff.reset();
    const json message = receive(status);
    if (status.MPI_TAG == kStop) return 0;
    if (status.MPI_TAG == kAbandon) continue;  // it came after the batch went back
    if (fault.garble && answered++ == fault.after) {  // at once: rank 0 has done little meanwhile
      std::vector<std::uint8_t> cut = json::to_cbor(message);
      cut.resize(cut.size() / 2);
      send(0, kResult, cut);
      continue;
    }
    // The batch runs on other threads while this one (the only one that calls MPI) listens
    // for rank 0's kAbandon.
    auto reply = std::async(std::launch::async, [&message] { return simulate_batch(message); });
    while (reply.wait_for(std::chrono::milliseconds(2)) != std::future_status::ready) {
      if (waiting(0, kAbandon, status)) {
        receive(status);
        interrupt_flag() = true;
      }
    }
    for (const std::vector<std::uint8_t>& part : reply_messages(reply.get(), message)) send(0, kResult, part);
    if (fault.freeze) ++answered;
  }
}

std::string mpi_library_version() {
  char text[MPI_MAX_LIBRARY_VERSION_STRING];
  int length = 0;
  MPI_Get_library_version(text, &length);
  std::string version(text, static_cast<std::size_t>(length));
  if (const auto comma = version.find(','); comma != std::string::npos) version.resize(comma);
  return "MPI (" + version + ")";
}

}  // namespace wormtune

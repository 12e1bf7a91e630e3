// `ncsmac run` over the ranks of an MPI job (docs/mpi.md). Rank 0 coordinates: it owns the
// store and the task list, simulates on its own threads too, and hands tasks out one at a
// time to the workers that ask (dynamic load balance: a rank asks again as soon as it has a
// free thread). Workers simulate and send each outcome back whole; only rank 0 reports it,
// so the store is written by one process, as in a run of threads. A task's result is
// sim::simulate of its (point, repetition) wherever it ran, sent bit for bit
// (experiment/run_result_codec.hpp), so the results equal a single process's.
//
// MPI is started only by `run` and only when the process was launched by an MPI launcher
// (OpenMPI's mpirun, or srun with PMI/PMIx); a process started by hand, or an mpirun of one
// rank, runs on its threads exactly as without MPI. Only the main thread calls MPI
// (MPI_THREAD_FUNNELED); the simulations run on experiment::SimulationPool's threads.
#include <mpi.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "ncsmac/experiment/run_result_codec.hpp"
#include "ncsmac/experiment/simulation_pool.hpp"
#include "ncsmac/version.hpp"
#include "task_distribution.hpp"

namespace ncsmac::cli {
namespace {

// The messages between a worker and rank 0, in the order a worker meets them: hello (its
// scenario identity and build), then requests, each answered by exactly one task or
// no_more; outcomes as its tasks end; bye last. Rank 0 may send stop at any time: the worker
// abandons its running tasks and asks for nothing more. MPI keeps the order of the messages
// between two ranks, so a worker's bye arrives after all it sent before.
enum Tag : int { kHello = 1, kRequest, kTask, kNoMore, kStop, kOutcome, kBye };

constexpr int kCoordinator = 0;
// The driver loops wait this long for a simulation's outcome before they look for messages
// again: the most a request waits for its answer when nothing else happens. Each rank holds
// one task more than it has threads, so that wait is hidden behind a running simulation.
constexpr std::chrono::microseconds kPollInterval{500};

struct MpiState {
  bool started = false;      // this process called MPI_Init_thread
  bool distributed = false;  // started with more than one rank
  int rank = 0;
  int size = 1;
  // From MPI's start on every rank of several until this rank's part of the run's ending is
  // done (rank 0: every worker said bye; a worker: it said bye). An exit before then ends the
  // whole job, for the other ranks would wait for this one.
  bool in_run = false;
};
MpiState g_mpi;

bool environment_has(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0';
}

// OpenMPI's mpirun sets OMPI_COMM_WORLD_SIZE; srun sets PMIX_RANK (--mpi=pmix) or PMI_RANK
// (--mpi=pmi2).
bool launched_by_mpi() {
  return environment_has("OMPI_COMM_WORLD_SIZE") || environment_has("PMIX_RANK") || environment_has("PMI_RANK");
}

// srun of several tasks without an MPI plugin: every process would think it is alone and
// write the same store.
void refuse_srun_without_pmi() {
  const char* tasks = std::getenv("SLURM_STEP_NUM_TASKS");
  if (tasks == nullptr || std::atoi(tasks) <= 1 || launched_by_mpi()) return;
  throw std::runtime_error(fmt::format(
      "srun started {} tasks without MPI (no PMI_RANK or PMIX_RANK in the environment): each would run the "
      "whole sweep into the same store; use srun --mpi=pmix (or --mpi=pmi2), or mpirun inside the "
      "allocation (docs/mpi.md)",
      tasks));
}

void check(int status, const char* call) {
  if (status != MPI_SUCCESS) throw std::runtime_error(fmt::format("{} failed (MPI error {})", call, status));
}

void send(std::string_view bytes, int to, Tag tag) {
  check(MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD), "MPI_Send");
}

struct Message {
  int from = 0;
  Tag tag = kHello;
  std::string bytes;
};

// The next message from `from` (MPI_ANY_SOURCE: anyone) if one has arrived.
std::optional<Message> receive_if_any(int from) {
  int arrived = 0;
  MPI_Status status;
  check(MPI_Iprobe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status), "MPI_Iprobe");
  if (!arrived) return std::nullopt;
  int count = 0;
  check(MPI_Get_count(&status, MPI_BYTE, &count), "MPI_Get_count");
  Message message{status.MPI_SOURCE, static_cast<Tag>(status.MPI_TAG), std::string(static_cast<std::size_t>(count), '\0')};
  check(MPI_Recv(message.bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE),
        "MPI_Recv");
  return message;
}

template <typename T>
void append(std::string& bytes, T value) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  bytes.append(raw, sizeof(T));
}

template <typename T>
T read_at(std::string_view bytes, std::size_t at) {
  if (bytes.size() < at + sizeof(T)) throw std::runtime_error("a message from another rank is cut short");
  T value;
  std::memcpy(&value, bytes.data() + at, sizeof(T));
  return value;
}

// A task: point, repetition.
std::string task_message(std::size_t point, std::uint64_t repetition) {
  std::string bytes;
  append<std::uint64_t>(bytes, point);
  append<std::uint64_t>(bytes, repetition);
  return bytes;
}

// An outcome: kind, point, repetition, then the encoded result (result) or the error (failed).
constexpr std::size_t kOutcomeHeaderBytes = 1 + 8 + 8;
std::string outcome_message(const experiment::TaskOutcome& outcome) {
  std::string bytes;
  append<std::uint8_t>(bytes, static_cast<std::uint8_t>(outcome.kind));
  append<std::uint64_t>(bytes, outcome.point);
  append<std::uint64_t>(bytes, outcome.repetition);
  if (outcome.result) bytes += experiment::encode_run_result(*outcome.result);
  if (outcome.kind == experiment::TaskOutcome::Kind::failed) bytes += outcome.error;
  return bytes;
}

experiment::TaskOutcome outcome_of(std::string_view bytes) {
  using Kind = experiment::TaskOutcome::Kind;
  experiment::TaskOutcome outcome;
  const auto kind = read_at<std::uint8_t>(bytes, 0);
  if (kind > static_cast<std::uint8_t>(Kind::unstarted)) throw std::runtime_error("a worker sent an unknown outcome");
  outcome.kind = static_cast<Kind>(kind);
  outcome.point = static_cast<std::size_t>(read_at<std::uint64_t>(bytes, 1));
  outcome.repetition = read_at<std::uint64_t>(bytes, 9);
  const std::string_view rest = bytes.substr(kOutcomeHeaderBytes);
  if (outcome.kind == Kind::result) outcome.result = experiment::decode_run_result(rest);
  if (outcome.kind == Kind::failed) outcome.error = std::string(rest);
  return outcome;
}

// What a worker and rank 0 must share: the scenario (its hash) and the build.
std::string identity_message(const std::string& scenario_identity) {
  return fmt::format("scenario {}, ncsmac {}", scenario_identity, kVersionAndRevision);
}

std::string processor_name() {
  char name[MPI_MAX_PROCESSOR_NAME];
  int length = 0;
  if (MPI_Get_processor_name(name, &length) != MPI_SUCCESS) return "?";
  return std::string(name, static_cast<std::size_t>(length));
}

class MpiTaskDistribution final : public TaskDistribution {
 public:
  bool coordinates() const override { return g_mpi.rank == kCoordinator; }

  experiment::RunSummary run(const std::vector<experiment::RunTask>& tasks, std::size_t threads,
                             const std::string& scenario_identity, const std::atomic<bool>& stop,
                             const experiment::TaskCallbacks& callbacks) override;

  void serve(const std::vector<const sim::SimulationConfig*>& configs, std::size_t threads,
             const std::string& scenario_identity, const std::atomic<bool>& stop) override;
};

experiment::RunSummary MpiTaskDistribution::run(const std::vector<experiment::RunTask>& tasks, std::size_t threads,
                                                const std::string& scenario_identity,
                                                const std::atomic<bool>& stop,
                                                const experiment::TaskCallbacks& callbacks) {
  if (!g_mpi.distributed) return experiment::run_tasks(tasks, threads, stop, callbacks);
  using Kind = experiment::TaskOutcome::Kind;
  experiment::RunSummary summary;
  std::size_t points = 0;
  for (const experiment::RunTask& t : tasks) points = std::max(points, t.point + 1);
  std::vector<bool> point_failed(points, false);
  std::vector<bool> failure_reported(points, false);
  std::vector<bool> said_bye(static_cast<std::size_t>(g_mpi.size), false);
  said_bye[kCoordinator] = true;
  const std::string expected_identity = identity_message(scenario_identity);
  std::string refusal;  // a worker that read another scenario or runs another build
  std::exception_ptr callback_failure;
  std::size_t next = 0;
  bool halted = false;

  // Every caller's exception ends the run as run_tasks does: nothing more is reported.
  const auto report = [&](auto&& call) {
    if (callback_failure) return;
    try {
      call();
    } catch (...) {
      callback_failure = std::current_exception();
    }
  };
  const auto count_finished = [&] {
    ++summary.finished;
    if (callbacks.on_progress) callbacks.on_progress(summary.finished, tasks.size());
  };
  const auto halting = [&] { return stop.load() || callback_failure || !refusal.empty(); };
  // Nothing is simulated before every worker has said it read the same scenario.
  int hellos = 0;
  std::deque<int> requests;  // the workers whose requests wait for an answer, in arrival order
  // The next task to hand out; tasks of a point that failed are skipped (finished).
  const auto next_task = [&]() -> const experiment::RunTask* {
    while (next < tasks.size() && !halting() && hellos == g_mpi.size - 1) {
      const experiment::RunTask& task = tasks[next++];
      if (task.point < points && !point_failed[task.point]) return &task;
      report(count_finished);
    }
    return nullptr;
  };
  const auto handle = [&](experiment::TaskOutcome outcome) {
    if (callback_failure || outcome.kind == Kind::unstarted) return;
    if (outcome.kind == Kind::abandoned) {
      ++summary.abandoned;
      return;
    }
    if (outcome.point >= points) throw std::runtime_error("a worker sent the outcome of an unknown point");
    report([&] {
      if (outcome.kind == Kind::result) {
        if (callbacks.on_result) callbacks.on_result(outcome.point, std::move(*outcome.result));
      } else {
        point_failed[outcome.point] = true;
        if (!failure_reported[outcome.point]) {
          failure_reported[outcome.point] = true;
          if (callbacks.on_failure) callbacks.on_failure(outcome.point, outcome.error);
        }
      }
      count_finished();
    });
  };

  experiment::SimulationPool pool(threads);
  const std::size_t local_capacity = pool.threads() + 1;
  for (;;) {
    if (!halted && halting()) {
      halted = true;
      pool.stop();
      for (int w = 1; w < g_mpi.size; ++w) {
        if (!said_bye[static_cast<std::size_t>(w)]) send({}, w, kStop);
      }
    }
    while (pool.in_flight() < local_capacity) {
      const experiment::RunTask* task = next_task();
      if (task == nullptr) break;
      pool.push(*task);
    }
    bool active = false;
    while (std::optional<Message> message = receive_if_any(MPI_ANY_SOURCE)) {
      active = true;
      switch (message->tag) {
        case kHello:
          ++hellos;
          if (message->bytes != expected_identity && refusal.empty()) {
            refusal = fmt::format("MPI rank {} differs from rank 0: it has {}, rank 0 has {}; every rank must "
                                  "read the same scenario file and --set list with the same ncsmac build",
                                  message->from, message->bytes, expected_identity);
          }
          break;
        case kRequest:
          requests.push_back(message->from);
          break;
        case kOutcome:
          handle(outcome_of(message->bytes));
          break;
        case kBye:
          said_bye[static_cast<std::size_t>(message->from)] = true;
          break;
        default:
          throw std::runtime_error(fmt::format("MPI rank {} sent an unknown message ({})", message->from,
                                               static_cast<int>(message->tag)));
      }
    }
    while (std::optional<experiment::TaskOutcome> outcome = pool.take()) {
      active = true;
      handle(std::move(*outcome));
    }
    // Requests are answered in their order once every worker has said hello (or at once with
    // no_more when the run halts).
    while (!requests.empty() && (halting() || hellos == g_mpi.size - 1)) {
      const experiment::RunTask* task = next_task();
      if (task != nullptr) {
        send(task_message(task->point, task->repetition), requests.front(), kTask);
      } else {
        send({}, requests.front(), kNoMore);
      }
      requests.pop_front();
    }
    if (pool.in_flight() == 0 && (halted || next >= tasks.size()) &&
        std::all_of(said_bye.begin(), said_bye.end(), [](bool b) { return b; })) {
      break;
    }
    if (!active) pool.wait(kPollInterval);
  }
  g_mpi.in_run = false;
  if (!refusal.empty()) throw std::runtime_error(refusal);
  if (callback_failure) std::rethrow_exception(callback_failure);
  summary.stopped = summary.finished < tasks.size();
  return summary;
}

void MpiTaskDistribution::serve(const std::vector<const sim::SimulationConfig*>& configs, std::size_t threads,
                                const std::string& scenario_identity, const std::atomic<bool>& stop) {
  send(identity_message(scenario_identity), kCoordinator, kHello);
  experiment::SimulationPool pool(threads);
  const std::size_t capacity = pool.threads() + 1;
  std::size_t requested = 0;  // requests not yet answered
  bool no_more = false;
  bool stopping = false;
  for (;;) {
    if (!stopping && stop.load()) {
      stopping = true;
      pool.stop();
    }
    while (!no_more && !stopping && pool.in_flight() + requested < capacity) {
      send({}, kCoordinator, kRequest);
      ++requested;
    }
    bool active = false;
    while (std::optional<Message> message = receive_if_any(kCoordinator)) {
      active = true;
      if (message->tag == kTask) {
        --requested;
        const auto point = static_cast<std::size_t>(read_at<std::uint64_t>(message->bytes, 0));
        const auto repetition = read_at<std::uint64_t>(message->bytes, 8);
        if (point < configs.size() && configs[point] != nullptr) {
          pool.push({point, configs[point], repetition});
        } else {
          experiment::TaskOutcome failed{experiment::TaskOutcome::Kind::failed, point, repetition, std::nullopt,
                                         fmt::format("point {} is invalid on MPI rank {}", point, g_mpi.rank)};
          send(outcome_message(failed), kCoordinator, kOutcome);
        }
      } else if (message->tag == kNoMore) {
        --requested;
        no_more = true;
      } else if (message->tag == kStop) {
        stopping = true;
        pool.stop();
      } else {
        throw std::runtime_error(fmt::format("rank 0 sent an unknown message ({})", static_cast<int>(message->tag)));
      }
    }
    while (std::optional<experiment::TaskOutcome> outcome = pool.take()) {
      active = true;
      send(outcome_message(*outcome), kCoordinator, kOutcome);
    }
    if ((no_more || stopping) && requested == 0 && pool.in_flight() == 0) break;
    if (!active) pool.wait(kPollInterval);
  }
  send({}, kCoordinator, kBye);
  g_mpi.in_run = false;
}

void start_mpi() {
  int provided = 0;
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  g_mpi.started = true;
  if (provided < MPI_THREAD_FUNNELED) {
    throw std::runtime_error("the MPI library does not allow threads beside MPI (MPI_THREAD_FUNNELED)");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &g_mpi.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_mpi.size);
  g_mpi.distributed = g_mpi.size > 1;
  g_mpi.in_run = g_mpi.distributed;
}

}  // namespace

TaskDistribution& task_distribution() {
  static MpiTaskDistribution distribution;
  static const bool started = [] {
    refuse_srun_without_pmi();
    if (launched_by_mpi()) start_mpi();
    return true;
  }();
  (void)started;
  return distribution;
}

int end_task_distribution(int exit_status) {
  if (!g_mpi.started) return exit_status;
  if (g_mpi.in_run) {
    // This rank leaves a distributed run before its end (an error): the others would wait.
    std::cerr << fmt::format("ncsmac: MPI rank {} of {} ({}) ends the MPI job\n", g_mpi.rank, g_mpi.size,
                             processor_name());
    MPI_Abort(MPI_COMM_WORLD, exit_status != 0 ? exit_status : 1);
  }
  MPI_Finalize();
  return exit_status;
}

}  // namespace ncsmac::cli

#include "scheduler.hpp"

#include <algorithm>
#include <array>
#include <csignal>
#include <list>
#include <stdexcept>
#include <string>
#include <utility>

#include <pthread.h>

#include "mpi_session.hpp"
#include "protocol.hpp"
#include "result_check.hpp"

namespace gaitevo {

using mpi::Tag;

MpiEvaluator::MpiEvaluator(MPI_Comm comm, const Config& cfg, StopPredicate stop,
                           TrialFunction local_trial)
    : comm_(comm), cfg_(cfg), stop_(std::move(stop)), trial_(std::move(local_trial)) {
  if (!trial_) trial_ = TrialFunction(&run_task);
  MPI_Comm_size(comm_, &size_);
  std::string text = to_toml(cfg_);
  for (int w = 1; w < size_; ++w) {
    MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, w, static_cast<int>(Tag::Config), comm_);
  }
  thread_ = std::thread([this] { local_loop(); });
}

MpiEvaluator::~MpiEvaluator() {
  {
    std::lock_guard<std::mutex> lk(mutex_);
    quit_ = true;
  }
  halt_.store(true);  // a batch abandoned by an exception: the local thread claims no more
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void MpiEvaluator::local_loop() {
  // Signals are for the main thread: it decides how to stop.
  sigset_t set;
  sigemptyset(&set);
  for (int s : {SIGUSR1, SIGUSR2, SIGTERM, SIGINT}) sigaddset(&set, s);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  int seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lk(mutex_);
      wake_.wait(lk, [&] { return quit_ || batch_ != seen; });
      if (quit_) return;
      seen = batch_;
    }
    long count = 0;
    try {
      for (;;) {
        if (halt_.load()) break;
        const int i = next_.fetch_add(1);
        if (i >= batch_size_) break;
        const auto t0 = std::chrono::steady_clock::now();
        const Task& task = (*tasks_)[static_cast<std::size_t>(i)];
        (*results_)[static_cast<std::size_t>(i)] = trial_(cfg_, task.spec, (*genomes_)[static_cast<std::size_t>(task.genome)]);
        local_trial_ns_.fetch_add(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                      std::chrono::steady_clock::now() - t0).count());
        local_trials_.fetch_add(1);
        ++count;
      }
    } catch (...) {
      local_error_ = std::current_exception();
      halt_.store(true);
    }
    local_count_ = count;
    finished_batch_.store(seen, std::memory_order_release);
  }
}

void MpiEvaluator::abandon_batch(int batch, std::list<PendingSend>& sends) noexcept {
  halt_.store(true);
  while (finished_batch_.load(std::memory_order_acquire) != batch) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::lock_guard<std::mutex> lk(mutex_);
  genomes_ = nullptr;
  tasks_ = nullptr;
  results_ = nullptr;
  // Not the evaluator's: it is destroyed before the workers are stopped, and MPI may read a
  // rendezvous send's buffer until then. Reachable until exit (no leak report), never freed.
  static auto* const kept = new std::list<PendingSend>;
  kept->splice(kept->end(), sends);
}

std::vector<TrialResult> MpiEvaluator::run(const std::vector<Genes>& genomes, const std::vector<Task>& tasks) {
  const int n = static_cast<int>(tasks.size());
  const int workers = size_ - 1;
  std::vector<TrialResult> results(static_cast<std::size_t>(n));
  std::vector<long> counts(static_cast<std::size_t>(size_), 0);
  std::vector<int> in_flight(static_cast<std::size_t>(size_), 0);
  std::list<PendingSend> sends;  // buffers must stay put until their send completes

  // 1 - Start the batch: the local thread claims genomes from the same counter.
  int batch = 0;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    genomes_ = &genomes;
    tasks_ = &tasks;
    results_ = &results;
    batch_size_ = n;
    next_.store(0);
    halt_.store(false);
    local_error_ = nullptr;
    batch = ++batch_;
  }
  wake_.notify_all();
  // Until the batch completes normally, leaving run() (a malformed result message, an MPI
  // error) first takes the local thread out of the batch (found by ASan, docs/RELIABILITY.md).
  struct Guard {
    MpiEvaluator& ev;
    int batch;
    std::list<PendingSend>& sends;
    bool completed = false;
    ~Guard() {
      if (!completed) ev.abandon_batch(batch, sends);
    }
  } guard{*this, batch, sends};

  bool stopping = false;
  int remote_done = 0;
  int remote_sent = 0;
  auto dispatch = [&](int w) {
    const int i = next_.fetch_add(1);
    if (i >= n) return false;
    const Task& task = tasks[static_cast<std::size_t>(i)];
    sends.push_back({MPI_REQUEST_NULL, mpi::genome_message(i, task.spec, genomes[static_cast<std::size_t>(task.genome)])});
    PendingSend& s = sends.back();
    MPI_Isend(s.buffer.data(), static_cast<int>(s.buffer.size()), MPI_DOUBLE, w,
              static_cast<int>(Tag::Genome), comm_, &s.request);
    ++in_flight[static_cast<std::size_t>(w)];
    ++remote_sent;
    return true;
  };
  // Two in flight keep a worker busy while its next genome travels; near the end of the
  // batch one is enough, so that no worker sits on a queued genome while others idle.
  auto top_up = [&](int w) {
    while (!stopping && !halt_.load()) {
      const int remaining = n - next_.load();
      const int depth = remaining > workers + 1 ? 2 : 1;
      if (in_flight[static_cast<std::size_t>(w)] >= depth || !dispatch(w)) break;
    }
  };
  for (int w = 1; w < size_; ++w) top_up(w);

  // 2 - Collect results, refill whoever answered, until every genome is back.
  // The master sleeps between polls, up to a twentieth of a trial (0.2 to 5 ms): well inside
  // one trial, so a worker's queued genome is replaced before it runs out, yet rarely
  // enough that the polling costs rank 0's evaluating thread (on the same core) nothing.
  mpi::Backoff backoff(1000);
  auto adapt_backoff = [&] {
    const long trials = local_trials_.load();
    if (trials == 0) return;
    const long long us = local_trial_ns_.load() / trials / 1000 / 20;
    backoff.set_max(static_cast<long>(std::clamp<long long>(us, 200, 5000)));
  };
  adapt_backoff();
  std::array<double, mpi::kResultMessageSize> msg{};
  for (;;) {
    bool progress = false;
    if (!stopping && stop_ && stop_()) {
      stopping = true;
      halt_.store(true);
    }
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, static_cast<int>(Tag::Result), comm_, &flag, &status);
    if (flag) {
      const int w = status.MPI_SOURCE;
      const int i = mpi::receive_result(comm_, status, n, msg);  // size, job, values checked
      results[static_cast<std::size_t>(i)] = mpi::result_from_message(msg);
      --in_flight[static_cast<std::size_t>(w)];
      ++counts[static_cast<std::size_t>(w)];
      ++remote_done;
      progress = true;
      top_up(w);
      adapt_backoff();
    }
    for (auto it = sends.begin(); it != sends.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      it = done ? sends.erase(it) : std::next(it);
    }
    // The local thread stops only when every genome is claimed or claiming was halted.
    const bool local_done = finished_batch_.load(std::memory_order_acquire) == batch;
    if (local_done && remote_done == remote_sent) break;
    if (progress) backoff.reset(); else backoff.wait();
  }
  for (auto& s : sends) MPI_Wait(&s.request, MPI_STATUS_IGNORE);
  guard.completed = true;

  {
    std::lock_guard<std::mutex> lk(mutex_);
    counts[0] = local_count_;
    genomes_ = nullptr;
    tasks_ = nullptr;
    results_ = nullptr;
  }
  if (local_error_) std::rethrow_exception(local_error_);
  const long done = counts[0] + remote_done;
  if (done < n) throw EvaluationInterrupted();
  account(counts, results);
  return results;
}

void stop_workers(MPI_Comm comm) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  for (int w = 1; w < size; ++w) {
    MPI_Send(nullptr, 0, MPI_CHAR, w, static_cast<int>(Tag::Stop), comm);
  }
}

}  // namespace gaitevo

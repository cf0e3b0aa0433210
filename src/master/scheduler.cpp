#include "scheduler.hpp"

#include <algorithm>
#include <array>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <list>
#include <numeric>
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
                           TrialFunction local_trial, bool local)
    : comm_(comm), local_(local), cfg_(cfg), stop_(std::move(stop)), trial_(std::move(local_trial)) {
  if (!trial_) trial_ = TrialFunction(&run_task);
  MPI_Comm_size(comm_, &size_);
  std::string text = to_toml(cfg_);
  for (int w = 1; w < size_; ++w) {
    MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, w, static_cast<int>(Tag::Config), comm_);
  }
  if (size_ < 2) local_ = true;  // nobody else to run the tasks
  if (local_) thread_ = std::thread([this] { local_loop(); });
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

int MpiEvaluator::claim(int w) {
  std::lock_guard<std::mutex> lk(mutex_);
  int i = -1;
  if (!redo_.empty()) {
    i = redo_.front();
    redo_.pop_front();
  } else if (next_.load() < batch_size_) {
    const int k = next_.fetch_add(1);
    if (k >= batch_size_) return -1;
    i = order_[static_cast<std::size_t>(k)];
  } else {
    return -1;
  }
  owner_[static_cast<std::size_t>(i)] = w;
  return i;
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
        const int i = claim(0);
        if (i < 0) {
          // Nothing left now; a hung rank may still give tasks back until the batch is over.
          std::unique_lock<std::mutex> lk(mutex_);
          // (a timeout too: halt_ is set without the mutex, so its notification can come early)
          wake_.wait_for(lk, std::chrono::milliseconds(10),
                         [&] { return quit_ || halt_.load() || batch_over_ || !redo_.empty(); });
          if (quit_ || halt_.load() || batch_over_) break;
          continue;
        }
        const auto t0 = Clock::now();
        const Task& task = (*tasks_)[static_cast<std::size_t>(i)];
        (*results_)[static_cast<std::size_t>(i)] = trial_(cfg_, task.spec, (*genomes_)[static_cast<std::size_t>(task.genome)]);
        local_trial_ns_.fetch_add(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count());
        local_trials_.fetch_add(1);
        {
          std::lock_guard<std::mutex> lk(mutex_);
          owner_[static_cast<std::size_t>(i)] = -2;
        }
        local_done_.fetch_add(1);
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
  wake_.notify_all();
  while (finished_batch_.load(std::memory_order_acquire) != batch) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  detach_batch();
  // Not the evaluator's: it is destroyed before the workers are stopped, and MPI may read a
  // rendezvous send's buffer until then. Reachable until exit (no leak report), never freed.
  static auto* const kept = new std::list<PendingSend>;
  kept->splice(kept->end(), sends);
}

int MpiEvaluator::hung_ranks() const {
  return static_cast<int>(std::count(hung_.begin(), hung_.end(), 1));
}

void MpiEvaluator::record_task_time(double s) {
  if (task_s_.size() < kTaskSample) task_s_.push_back(s);
  else task_s_[task_count_ % kTaskSample] = s;
  ++task_count_;
  if (task_count_ - median_at_ >= 64 || median_at_ == 0) {
    std::vector<double> t = task_s_;
    auto mid = t.begin() + static_cast<std::ptrdiff_t>(t.size() / 2);
    std::nth_element(t.begin(), mid, t.end());
    median_s_ = *mid;
    median_at_ = task_count_;
  }
}

double MpiEvaluator::task_deadline() const {
  if (cfg_.run.task_timeout_s > 0) return cfg_.run.task_timeout_s;
  if (task_s_.empty()) return 30.0;
  return std::max(30.0, 20.0 * median_s_);
}

void MpiEvaluator::receive_hosts() {
  for (;;) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, static_cast<int>(Tag::Host), comm_, &flag, &status);
    if (!flag) return;
    int count = 0;
    MPI_Get_count(&status, MPI_CHAR, &count);
    std::string host(static_cast<std::size_t>(std::clamp(count, 0, MPI_MAX_PROCESSOR_NAME)), '\0');
    MPI_Recv(host.data(), static_cast<int>(host.size()), MPI_CHAR, status.MPI_SOURCE, static_cast<int>(Tag::Host), comm_,
             MPI_STATUS_IGNORE);
    hosts_[static_cast<std::size_t>(status.MPI_SOURCE)] = host;
  }
}

void MpiEvaluator::declare_hung(int w, double late_s, double deadline_s) {
  const std::size_t r = static_cast<std::size_t>(w);
  hung_[r] = 1;
  int given_back = 0;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    for (const Held& h : held_[r]) {
      const long long i = h.id - base_id_;
      if (i < 0 || i >= batch_size_ || owner_[static_cast<std::size_t>(i)] != w) continue;
      owner_[static_cast<std::size_t>(i)] = -1;
      redo_.push_back(static_cast<int>(i));
      ++given_back;
    }
  }
  held_[r].clear();
  wake_.notify_all();
  char line[320];
  std::snprintf(line, sizeof line,
                "gaitevo: warning: rank %d (host %s) has held a task for %.0f s (deadline %.0f s, "
                "run.task_timeout_s): its %d tasks go to the other ranks and nothing more is sent to it\n",
                w, hosts_[r].empty() ? "unknown" : hosts_[r].c_str(), late_s, deadline_s, given_back);
  std::cerr << line << std::flush;
}

std::vector<TrialResult> MpiEvaluator::run(const std::vector<Genes>& genomes, const std::vector<Task>& tasks) {
  Batch b{genomes, tasks};
  start_batch(b);
  // Until the batch completes normally, leaving run() (a malformed result message, an MPI
  // error) first takes the local thread out of the batch (found by ASan, docs/RELIABILITY.md).
  struct Guard {
    MpiEvaluator& ev;
    Batch& b;
    bool completed = false;
    ~Guard() {
      if (!completed) ev.abandon_batch(b.id, b.sends);
    }
  } guard{*this, b};
  for (int w = 1; w < size_; ++w) top_up(b, w);

  // Collect results, refill whoever answered, until every task is back. The master sleeps
  // between polls (adapt_backoff): well inside one trial, so a worker's queued genome is
  // replaced before it runs out, yet rarely enough that the polling costs rank 0's
  // evaluating thread (on the same core) nothing.
  mpi::Backoff backoff(1000);
  adapt_backoff(backoff);
  for (;;) {
    poll_stop(b);
    receive_hosts();
    bool progress = accept_result(b);
    if (progress) adapt_backoff(backoff);
    reap_sends(b);
    progress = check_deadlines(b) || progress;
    if (batch_complete(b)) break;
    // Stopped (or the local thread failed): once nothing is in flight on a live rank.
    const bool local_done = finished_batch_.load(std::memory_order_acquire) == b.id;
    if ((b.stopping || halt_.load()) && local_done && held_by_live() == 0) break;
    if (progress) backoff.reset(); else backoff.wait();
  }
  settle_sends(b);
  guard.completed = true;
  return finish_batch(b);
}

void MpiEvaluator::start_batch(Batch& b) {
  b.n = static_cast<int>(b.tasks.size());
  const std::size_t ranks = static_cast<std::size_t>(size_);
  b.results.assign(static_cast<std::size_t>(b.n), TrialResult{});
  b.counts.assign(ranks, 0);
  b.busy.assign(ranks, 0.0);
  b.local_ns_before = local_trial_ns_.load();
  if (hung_.size() != ranks) {
    hung_.assign(ranks, 0);
    hosts_.assign(ranks, "");
    held_.assign(ranks, {});
    answered_.assign(ranks, Clock::now());
  }
  for (auto& h : held_) h.clear();
  for (std::size_t w = 1; w < ranks; ++w) b.live_workers += !hung_[w];
  // The local thread claims tasks from the same counter.
  {
    std::lock_guard<std::mutex> lk(mutex_);
    genomes_ = &b.genomes;
    tasks_ = &b.tasks;
    results_ = &b.results;
    batch_size_ = b.n;
    next_.store(0);
    halt_.store(false);
    batch_over_ = false;
    redo_.clear();
    owner_.assign(static_cast<std::size_t>(b.n), -1);
    order_.resize(static_cast<std::size_t>(b.n));
    std::iota(order_.begin(), order_.end(), 0);
    std::stable_sort(order_.begin(), order_.end(), [&](int x, int y) {
      return b.tasks[static_cast<std::size_t>(x)].expected_s > b.tasks[static_cast<std::size_t>(y)].expected_s;
    });
    local_done_.store(0);
    local_error_ = nullptr;
    b.id = ++batch_;
  }
  if (!local_) finished_batch_.store(b.id, std::memory_order_release);  // no local thread
  wake_.notify_all();
}

bool MpiEvaluator::dispatch(Batch& b, int w) {
  const int i = claim(w);
  if (i < 0) return false;
  const Task& task = b.tasks[static_cast<std::size_t>(i)];
  const long long id = base_id_ + i;
  b.sends.push_back({MPI_REQUEST_NULL, mpi::genome_message(id, task.spec, b.genomes[static_cast<std::size_t>(task.genome)]), w});
  PendingSend& s = b.sends.back();
  MPI_Isend(s.buffer.data(), static_cast<int>(s.buffer.size()), MPI_DOUBLE, w, static_cast<int>(Tag::Genome), comm_,
            &s.request);
  held_[static_cast<std::size_t>(w)].push_back({id, Clock::now()});
  return true;
}

void MpiEvaluator::top_up(Batch& b, int w) {
  while (!b.stopping && !halt_.load() && !hung_[static_cast<std::size_t>(w)]) {
    const int remaining = b.n - std::min(b.n, next_.load());
    const int depth = remaining > b.live_workers + 1 ? 2 : 1;
    if (static_cast<int>(held_[static_cast<std::size_t>(w)].size()) >= depth || !dispatch(b, w)) break;
  }
}

void MpiEvaluator::poll_stop(Batch& b) {
  if (b.stopping || !stop_ || !stop_()) return;
  b.stopping = true;
  halt_.store(true);
  wake_.notify_all();
}

void MpiEvaluator::adapt_backoff(mpi::Backoff& backoff) const {
  const long trials = local_trials_.load();
  if (trials == 0) return;
  const long long us = local_trial_ns_.load() / trials / 1000 / 20;
  backoff.set_max(static_cast<long>(std::clamp<long long>(us, 200, 5000)));
}

bool MpiEvaluator::accept_result(Batch& b) {
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(MPI_ANY_SOURCE, static_cast<int>(Tag::Result), comm_, &flag, &status);
  if (!flag) return false;
  std::array<double, mpi::kResultMessageSize> msg{};
  const int w = status.MPI_SOURCE;
  const std::size_t r = static_cast<std::size_t>(w);
  const long long id = mpi::receive_result(comm_, status, base_id_ + b.n, msg);  // size, id, values checked
  const auto now = Clock::now();
  auto& held = held_[r];
  const auto it = std::find_if(held.begin(), held.end(), [&](const Held& h) { return h.id == id; });
  double took = 0.0;
  if (it != held.end()) {
    took = std::chrono::duration<double>(now - std::max(it->sent, answered_[r])).count();
    record_task_time(took);
    held.erase(it);
  }
  answered_[r] = now;
  // A result of an earlier batch, or of a task given to another rank since: discarded.
  const long long i = id - base_id_;
  bool mine = false;
  if (i >= 0 && !hung_[r]) {
    std::lock_guard<std::mutex> lk(mutex_);
    mine = owner_[static_cast<std::size_t>(i)] == w;
    if (mine) owner_[static_cast<std::size_t>(i)] = -2;
  }
  if (mine) {
    b.results[static_cast<std::size_t>(i)] = mpi::result_from_message(msg);
    ++b.counts[r];
    b.busy[r] += took;
    ++b.remote_done;
  }
  top_up(b, w);
  return true;
}

void MpiEvaluator::reap_sends(Batch& b) {
  for (auto it = b.sends.begin(); it != b.sends.end();) {
    if (hung_[static_cast<std::size_t>(it->rank)]) {
      ++it;  // may never complete; kept (settle_sends)
      continue;
    }
    int done = 0;
    MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
    it = done ? b.sends.erase(it) : std::next(it);
  }
}

bool MpiEvaluator::check_deadlines(Batch& b) {
  // A worker whose oldest task is past the deadline is hung (checked from 30 s on, the
  // smallest deadline, so the median is rarely computed).
  const auto now = Clock::now();
  const double first_check_s = std::min(30.0, cfg_.run.task_timeout_s > 0 ? cfg_.run.task_timeout_s : 30.0);
  bool found = false;
  for (std::size_t w = 1; w < hung_.size(); ++w) {
    if (hung_[w] || held_[w].empty()) continue;
    const double late = std::chrono::duration<double>(now - std::max(held_[w].front().sent, answered_[w])).count();
    if (late < first_check_s) continue;
    const double deadline = task_deadline();
    if (late < deadline) continue;
    declare_hung(static_cast<int>(w), late, deadline);
    --b.live_workers;
    if (b.live_workers == 0 && !local_) throw std::runtime_error("every worker rank hung and rank 0 runs no tasks (--no-local)");
    for (int v = 1; v < size_; ++v) top_up(b, v);  // the others take its tasks
    found = true;
  }
  return found;
}

bool MpiEvaluator::batch_complete(const Batch& b) {
  if (b.remote_done + local_done_.load() != b.n) return false;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    batch_over_ = true;
  }
  wake_.notify_all();
  while (finished_batch_.load(std::memory_order_acquire) != b.id) std::this_thread::sleep_for(std::chrono::microseconds(50));
  return true;
}

std::size_t MpiEvaluator::held_by_live() const {
  std::size_t k = 0;
  for (std::size_t w = 1; w < hung_.size(); ++w) k += hung_[w] ? 0 : held_[w].size();
  return k;
}

void MpiEvaluator::settle_sends(Batch& b) {
  // Sends to hung ranks may never complete: their buffers are kept until the process ends.
  std::list<PendingSend> to_hung;
  for (auto it = b.sends.begin(); it != b.sends.end();) {
    if (hung_[static_cast<std::size_t>(it->rank)]) {
      auto next = std::next(it);
      to_hung.splice(to_hung.end(), b.sends, it);
      it = next;
    } else {
      MPI_Wait(&it->request, MPI_STATUS_IGNORE);
      it = b.sends.erase(it);
    }
  }
  if (!to_hung.empty()) {
    static auto* const kept = new std::list<PendingSend>;
    kept->splice(kept->end(), to_hung);
  }
}

void MpiEvaluator::detach_batch() {
  std::lock_guard<std::mutex> lk(mutex_);
  genomes_ = nullptr;
  tasks_ = nullptr;
  results_ = nullptr;
}

std::vector<TrialResult> MpiEvaluator::finish_batch(Batch& b) {
  base_id_ += b.n;
  {
    std::lock_guard<std::mutex> lk(mutex_);
    b.counts[0] = local_count_;
  }
  detach_batch();
  if (local_error_) std::rethrow_exception(local_error_);
  const long done = b.counts[0] + b.remote_done;
  if (done < b.n) throw EvaluationInterrupted();
  b.busy[0] = 1e-9 * double(local_trial_ns_.load() - b.local_ns_before);
  account(b.counts, b.busy, b.results);
  return std::move(b.results);
}

namespace {

// Tag::Stop to every worker not in `skip`: empty, or carrying the code to leave with.
void send_stops(MPI_Comm comm, const std::vector<char>& skip, const int* code) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  for (int w = 1; w < size; ++w) {
    if (static_cast<std::size_t>(w) < skip.size() && skip[static_cast<std::size_t>(w)]) continue;
    MPI_Send(code, code ? 1 : 0, MPI_INT, w, static_cast<int>(Tag::Stop), comm);
  }
}

}  // namespace

void stop_workers(MPI_Comm comm, const std::vector<char>& skip) { send_stops(comm, skip, nullptr); }

void release_workers(MPI_Comm comm, const std::vector<char>& hung, int code) { send_stops(comm, hung, &code); }

}  // namespace gaitevo

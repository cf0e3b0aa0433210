#pragma once
// Rank 0's evaluator under MPI: dynamic dispatch of genomes to the worker ranks plus one
// evaluating thread in rank 0 itself, so that `mpirun -np 2` on two cores keeps both cores
// simulating. Only the thread that constructed the evaluator calls MPI (MPI_THREAD_FUNNELED);
// the local thread only runs trials, one at a time (ODE's random seed is process-wide).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <list>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <mpi.h>

#include "evaluator.hpp"
#include "mpi_session.hpp"
#include "worker.hpp"

namespace gaitevo {

class MpiEvaluator : public Evaluator {
 public:
  // Sends the configuration to every worker and starts the local evaluating thread.
  // `local_trial` replaces evaluate_genes in rank 0's thread (tests).
  // `local` false: rank 0 only dispatches (`bench --scheduler --no-local`, the master's ceiling).
  MpiEvaluator(MPI_Comm comm, const Config& cfg, StopPredicate stop = {},
               TrialFunction local_trial = {}, bool local = true);
  // Joins the local thread. Does not stop the workers (stop_workers does).
  ~MpiEvaluator() override;
  MpiEvaluator(const MpiEvaluator&) = delete;
  MpiEvaluator& operator=(const MpiEvaluator&) = delete;

  // Each worker is kept fed one task ahead (two in flight) while enough tasks remain; the
  // next task goes to whoever is free first, the longest expected (Task::expected_s) first,
  // so that the generation's barrier does not wait for a long trial started last. Results are
  // stored by task index: the order changes no bit.
  // On a stop request: dispatches nothing more, waits for the trials in flight, throws
  // EvaluationInterrupted.
  // A worker that holds a task past the deadline (run.task_timeout_s; 0: max(30 s, 20 x the
  // median task time so far)) is hung: its tasks go to the other ranks (rank 0's thread
  // included, so a run with no worker left goes on alone), nothing more is sent to it, and
  // one line on stderr names it. Results are the same bits whoever ran the task.
  std::vector<TrialResult> run(const std::vector<Genes>& genomes, const std::vector<Task>& tasks) override;
  int ranks() const override { return size_; }
  // Worker ranks found hung so far (they never finish: the job must end without MPI_Finalize).
  int hung_ranks() const;
  std::vector<char> hung_mask() const { return hung_; }
  // Wall seconds rank 0's own thread has spent in trials, and how many it ran.
  double local_busy_s() const { return 1e-9 * double(local_trial_ns_.load()); }
  long local_trials() const { return local_trials_.load(); }

 private:
  // A genome message in flight: its buffer must stay put until the send completes.
  struct PendingSend {
    MPI_Request request;
    std::vector<double> buffer;
    int rank;
  };
  // A task a worker holds: its id and when it was sent.
  struct Held {
    long long id;
    std::chrono::steady_clock::time_point sent;
  };
  using Clock = std::chrono::steady_clock;
  // One run() call, as its stages share it (rank 0's thread; the local thread sees only
  // `results`, through results_).
  struct Batch {
    Batch(const std::vector<Genes>& g, const std::vector<Task>& t) : genomes(g), tasks(t) {}
    const std::vector<Genes>& genomes;
    const std::vector<Task>& tasks;
    int n = 0;                          // tasks in the batch
    int id = 0;                         // batch_ when it started
    std::vector<TrialResult> results;   // by task index
    std::vector<long> counts;           // per rank: tasks it ran
    std::vector<double> busy;           // per rank: their wall seconds
    long long local_ns_before = 0;      // local_trial_ns_ at the start
    std::list<PendingSend> sends;       // buffers stay put until their send completes
    bool stopping = false;              // a stop was asked for: dispatch nothing more
    int remote_done = 0;                // results accepted from workers
    int live_workers = 0;               // workers not found hung
  };
  // run()'s stages, in order: start_batch; then, until every task is back (batch_complete)
  // or a stop has drained, poll_stop, accept_result, reap_sends, check_deadlines; then
  // settle_sends and finish_batch.
  void start_batch(Batch& b);
  bool dispatch(Batch& b, int w);
  // Two in flight keep a worker busy while its next genome travels; near the end of the
  // batch one is enough, so that no worker sits on a queued genome while others idle.
  void top_up(Batch& b, int w);
  void poll_stop(Batch& b);
  bool accept_result(Batch& b);      // one waiting result, if any; true when one came
  void reap_sends(Batch& b);
  bool check_deadlines(Batch& b);    // true when a worker was found hung
  bool batch_complete(const Batch& b);  // every task back: the local thread is told, joined
  std::size_t held_by_live() const;
  void settle_sends(Batch& b);
  std::vector<TrialResult> finish_batch(Batch& b);
  // The master's pause between polls, up to a twentieth of a local trial (0.2 to 5 ms).
  void adapt_backoff(mpi::Backoff& backoff) const;
  // Clears the batch pointers the local thread reads (under mutex_).
  void detach_batch();
  void local_loop();
  // The next task for the claimer (rank w, or 0 for the local thread): a task given back by a
  // hung rank first, else the next new one; -1 when none is left now. Takes mutex_.
  int claim(int w);
  // The deadline of a task, in seconds.
  double task_deadline() const;
  // Rank w holds its oldest task past the deadline: gives its tasks back, sends it nothing more.
  void declare_hung(int w, double late_s, double deadline_s);
  void receive_hosts();
  // run() left by an exception: halts the local thread and waits until it is out of the
  // batch (it writes into run()'s results), and keeps the buffers of unfinished sends alive
  // until the process ends (MPI may still read them).
  void abandon_batch(int batch, std::list<PendingSend>& sends) noexcept;

  MPI_Comm comm_;
  int size_ = 1;
  bool local_ = true;
  Config cfg_;
  StopPredicate stop_;
  TrialFunction trial_;

  // Shared with the local thread.
  std::mutex mutex_;
  std::condition_variable wake_;
  bool quit_ = false;
  int batch_ = 0;                       // incremented per evaluate() call
  std::atomic<int> finished_batch_{0};  // last batch the local thread is done with
  std::atomic<int> next_{0};            // next unclaimed genome index
  std::atomic<bool> halt_{false};       // claim nothing more
  bool batch_over_ = false;             // every task of the batch has its result (mutex_)
  std::deque<int> redo_;                // tasks given back by a hung rank (mutex_)
  std::vector<int> owner_;              // who runs task i: a rank, -1 nobody (yet), -2 done (mutex_)
  std::vector<int> order_;              // dispatch order: longest expected first (Task::expected_s)
  std::atomic<int> local_done_{0};      // tasks the local thread finished in this batch
  int batch_size_ = 0;
  const std::vector<Genes>* genomes_ = nullptr;
  const std::vector<Task>* tasks_ = nullptr;
  std::vector<TrialResult>* results_ = nullptr;
  long local_count_ = 0;
  std::atomic<long long> local_trial_ns_{0};  // wall time of every local trial so far
  std::atomic<long> local_trials_{0};
  std::exception_ptr local_error_;
  std::thread thread_;

  // Rank 0's thread only (MPI).
  long long base_id_ = 0;                    // id of the batch's task 0 (ids are unique per run)
  std::vector<char> hung_;                   // per rank: found hung, sent nothing more
  std::vector<std::string> hosts_;           // per rank: its host name, once it said it
  std::vector<std::deque<Held>> held_;       // per rank: the tasks it holds, oldest first
  std::vector<Clock::time_point> answered_;  // per rank: when its last result came
  // Wall times of the last kTaskSample remote tasks (a ring), and their median, recomputed
  // every 64 new ones (the deadline's "20 x the median").
  static constexpr std::size_t kTaskSample = 4096;
  std::vector<double> task_s_;
  std::size_t task_count_ = 0;
  std::size_t median_at_ = 0;
  double median_s_ = 0.0;
  void record_task_time(double s);
};

// Sends Tag::Stop to every worker rank of comm; each leaves its loop and exits 0. Ranks marked
// in `skip` (hung: MpiEvaluator::hung_mask) get nothing: a send to a stopped rank may block.
void stop_workers(MPI_Comm comm, const std::vector<char>& skip = {});

// Ends the job without MPI_Finalize, for a run with hung ranks: every worker not in `hung`
// exits with `code` once it has run the tasks sent before, as rank 0 then does
// (mpi::Session::leave, finish_worker). A worker waiting in MPI_Finalize's fence for a
// stopped rank while mpirun tore the job down once hung Open MPI 4.1's mpirun (CI,
// mpi.hung_worker, the likely cause): no rank enters the fence.
void release_workers(MPI_Comm comm, const std::vector<char>& hung, int code);

}  // namespace gaitevo

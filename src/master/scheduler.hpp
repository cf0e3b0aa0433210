#pragma once
// Rank 0's evaluator under MPI: dynamic dispatch of genomes to the worker ranks plus one
// evaluating thread in rank 0 itself, so that `mpirun -np 2` on two cores keeps both cores
// simulating. Only the thread that constructed the evaluator calls MPI (MPI_THREAD_FUNNELED);
// the local thread only runs trials, one at a time (ODE's random seed is process-wide).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <list>
#include <mutex>
#include <thread>
#include <vector>

#include <mpi.h>

#include "evaluator.hpp"
#include "worker.hpp"

namespace gaitevo {

class MpiEvaluator : public Evaluator {
 public:
  // Sends the configuration to every worker and starts the local evaluating thread.
  // `local_trial` replaces evaluate_genes in rank 0's thread (tests).
  MpiEvaluator(MPI_Comm comm, const Config& cfg, StopPredicate stop = {},
               TrialFunction local_trial = {});
  // Joins the local thread. Does not stop the workers (stop_workers does).
  ~MpiEvaluator() override;
  MpiEvaluator(const MpiEvaluator&) = delete;
  MpiEvaluator& operator=(const MpiEvaluator&) = delete;

  // Each worker is kept fed one task ahead (two in flight) while enough tasks remain; the
  // next task goes to whoever is free first. Results are stored by task index.
  // On a stop request: dispatches nothing more, waits for the trials in flight, throws
  // EvaluationInterrupted.
  std::vector<TrialResult> run(const std::vector<Genes>& genomes, const std::vector<Task>& tasks) override;
  int ranks() const override { return size_; }

 private:
  // A genome message in flight: its buffer must stay put until the send completes.
  struct PendingSend {
    MPI_Request request;
    std::vector<double> buffer;
  };
  void local_loop();
  // run() left by an exception: halts the local thread and waits until it is out of the
  // batch (it writes into run()'s results), and keeps the buffers of unfinished sends alive
  // until the process ends (MPI may still read them).
  void abandon_batch(int batch, std::list<PendingSend>& sends) noexcept;

  MPI_Comm comm_;
  int size_ = 1;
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
  int batch_size_ = 0;
  const std::vector<Genes>* genomes_ = nullptr;
  const std::vector<Task>* tasks_ = nullptr;
  std::vector<TrialResult>* results_ = nullptr;
  long local_count_ = 0;
  std::atomic<long long> local_trial_ns_{0};  // wall time of every local trial so far
  std::atomic<long> local_trials_{0};
  std::exception_ptr local_error_;
  std::thread thread_;
};

// Sends Tag::Stop to every worker rank of comm; each leaves its loop and exits 0.
void stop_workers(MPI_Comm comm);

}  // namespace gaitevo

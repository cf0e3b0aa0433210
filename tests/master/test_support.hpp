#pragma once
// Shared by the master's tests: a test double for the GA's Evaluator that scores each
// genome in-process with one function (no physics, no MPI), and a temporary folder.
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "evaluator.hpp"

namespace gaitevo::test {

class PerGenomeEvaluator : public Evaluator {
 public:
  std::vector<TrialResult> run(const std::vector<Genes>& genomes, const std::vector<Task>& tasks) override {
    std::vector<TrialResult> out;
    out.reserve(tasks.size());
    for (const Task& t : tasks) {
      out.push_back(score(genomes[std::size_t(t.genome)], t.spec));
      ++calls;
    }
    return out;
  }
  long calls = 0;  // tasks scored so far

 protected:
  // The score of one genome; the task's condition is ignored unless a test overrides this.
  virtual TrialResult score(const Genes& g, const TaskSpec&) const { return score(g); }
  virtual TrialResult score(const Genes& g) const = 0;
};

// A fresh folder under /tmp, removed with everything in it at the end of the scope.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& prefix = "gaitevo-test") {
    std::string tmpl = "/tmp/" + prefix + "-XXXXXX";
    path = mkdtemp(tmpl.data());
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

}  // namespace gaitevo::test

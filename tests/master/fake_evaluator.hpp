#pragma once
// Test double for the GA's Evaluator: scores each genome in-process with one function
// (no physics, no MPI), counting the genomes it scored.
#include <vector>

#include "evaluator.hpp"

namespace gaitevo::test {

class PerGenomeEvaluator : public Evaluator {
 public:
  std::vector<TrialResult> evaluate(const std::vector<Genes>& genomes) override {
    std::vector<TrialResult> out;
    out.reserve(genomes.size());
    for (const Genes& g : genomes) {
      out.push_back(score(g));
      ++calls;
    }
    return out;
  }
  long calls = 0;  // genomes scored so far

 protected:
  virtual TrialResult score(const Genes& g) const = 0;
};

}  // namespace gaitevo::test

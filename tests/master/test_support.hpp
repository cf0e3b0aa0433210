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

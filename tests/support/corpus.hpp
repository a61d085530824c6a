// Runs a fuzz corpus of input cases (the issue 18 corpora): each case goes
// through `outcome(case, loaded)`, which returns "" when the case loaded (and
// counts it in `loaded`) or was refused as it must be, and otherwise says
// what went wrong. Each defect fails the test, named by the case's `what`;
// the counts are printed, `loaded_word` naming the ones that went through.
#pragma once

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstddef>
#include <iostream>
#include <string>
#include <vector>

namespace cryodrill::test {

struct CorpusCounts {
  std::size_t cases = 0;
  std::size_t loaded = 0;
  std::size_t defects = 0;
};

template <class Case, class Outcome>
CorpusCounts run_corpus(const std::vector<Case>& cases, Outcome&& outcome,
                        const char* loaded_word = "loaded") {
  CorpusCounts counts;
  counts.cases = cases.size();
  for (const Case& c : cases) {
    const std::string problem = outcome(c, counts.loaded);
    if (!problem.empty()) {
      ++counts.defects;
      ADD_FAILURE() << c.what << ": " << problem;
    }
  }
  std::cout << fmt::format("{} cases: {} {}, {} refused, {} defects\n", counts.cases, counts.loaded,
                           loaded_word, counts.cases - counts.loaded - counts.defects,
                           counts.defects);
  return counts;
}

}  // namespace cryodrill::test

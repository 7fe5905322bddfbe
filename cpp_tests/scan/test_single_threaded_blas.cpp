// The guard that keeps OpenBLAS on one thread while an ICP runs, and gives its setting back.
#include "hyojo/scan/single_threaded_blas.hpp"

#include <gtest/gtest.h>

#include <optional>

extern "C" {
int openblas_get_num_threads(void);
void openblas_set_num_threads(int);
}

namespace hyojo::registration {
namespace {

TEST(SingleThreadedBlas, OneThreadWhileAnyGuardLivesAndTheSettingBackAfterTheLast) {
  const int before = openblas_get_num_threads();
  openblas_set_num_threads(2);
  {
    std::optional<SingleThreadedBlas> first(std::in_place);
    EXPECT_EQ(openblas_get_num_threads(), 1);
    {
      const SingleThreadedBlas second;  // a second subject registering at the same time
      EXPECT_EQ(openblas_get_num_threads(), 1);
      first.reset();  // the first subject finishes while the second still runs
      EXPECT_EQ(openblas_get_num_threads(), 1);
    }
    EXPECT_EQ(openblas_get_num_threads(), 2);
  }
  openblas_set_num_threads(before);
}

}  // namespace
}  // namespace hyojo::registration

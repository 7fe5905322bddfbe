// OpenBLAS held at one thread while any non-rigid ICP runs (see the header for why).
#include "hyojo/scan/single_threaded_blas.hpp"

#include <mutex>

extern "C" {
int openblas_get_num_threads(void);
void openblas_set_num_threads(int);
}

namespace hyojo::registration {

namespace {
std::mutex lock;
int alive = 0;          // guards now in scope, on every thread
int threads_before = 1;  // OpenBLAS's setting when the first of them began
}  // namespace

SingleThreadedBlas::SingleThreadedBlas() {
  const std::lock_guard<std::mutex> guard(lock);
  if (alive++ == 0) {
    threads_before = openblas_get_num_threads();
    if (threads_before != 1) openblas_set_num_threads(1);
  }
}

SingleThreadedBlas::~SingleThreadedBlas() {
  const std::lock_guard<std::mutex> guard(lock);
  if (--alive == 0 && threads_before != 1) openblas_set_num_threads(threads_before);
}

}  // namespace hyojo::registration

// A parallel sum whose result does not depend on the number of threads: the range is cut into
// fixed chunks, each summed in order, and the chunk sums are added in order. A registration then
// gives the same bits on one core or on many, and whether scans run one or several at a time.
// Private to the registration sources.
#pragma once
#include <algorithm>
#include <vector>

namespace hyojo::registration {

// add_term(i, partial) adds term i into a partial sum; combine(total, partial) adds a partial sum
// into the total. Both start from copies of `zero`.
template <class T, class AddTerm, class Combine>
T chunked_sum(int n, const T& zero, AddTerm add_term, Combine combine, int chunk = 256) {
  const int chunks = n > 0 ? (n + chunk - 1) / chunk : 0;
  std::vector<T> partial(static_cast<size_t>(chunks), zero);
#pragma omp parallel for schedule(dynamic, 1)
  for (int c = 0; c < chunks; ++c) {
    const int end = std::min(n, (c + 1) * chunk);
    for (int i = c * chunk; i < end; ++i) add_term(i, partial[static_cast<size_t>(c)]);
  }
  T total = zero;
  for (const T& p : partial) combine(total, p);
  return total;
}

}  // namespace hyojo::registration

// The last few results of an expensive computation that depends only on the template (an ICP's
// symbolic analysis, the surface warp's factorisation), kept for the process so that every scan
// of a database, on any thread, reuses them. Read-only once made; the bits are those of a result
// made afresh. Process-wide state: bounded to `Kept` results.
#pragma once
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

namespace hyojo::registration {

template <typename Result, std::size_t Kept = 2>
class KeptForTheProcess {
 public:
  // The kept result for which `matches(result)` holds, or `make()`'s, which is then kept (the
  // oldest dropped). make() runs outside the lock: two threads may make the same result once each.
  template <typename Matches, typename Make>
  std::shared_ptr<const Result> find_or_make(Matches matches, Make make) {
    {
      const std::lock_guard<std::mutex> guard(lock_);
      for (const auto& result : kept_)
        if (matches(*result)) return result;
    }
    std::shared_ptr<const Result> made = make();
    const std::lock_guard<std::mutex> guard(lock_);
    kept_.push_back(made);
    if (kept_.size() > Kept) kept_.erase(kept_.begin());
    return made;
  }

 private:
  std::mutex lock_;
  std::vector<std::shared_ptr<const Result>> kept_;  // the most recent last
};

}  // namespace hyojo::registration

// Keeps OpenBLAS on one thread while a non-rigid ICP runs.
#pragma once

namespace hyojo::registration {

// Registration already runs one subject per core, and the supernodal factorisation's dense blocks
// go to OpenBLAS, whose own worker threads then take every core again: two subjects' calls queue
// on its one thread pool and its idle workers spin (a 4-subject database: 1.58 s a scan with
// OpenBLAS's threads, 1.12 s without). OpenBLAS's thread count is one setting for the process, so
// the first guard alive sets it to 1 and the last one gone puts back what it was.
class SingleThreadedBlas {
 public:
  SingleThreadedBlas();
  ~SingleThreadedBlas();
  SingleThreadedBlas(const SingleThreadedBlas&) = delete;
  SingleThreadedBlas& operator=(const SingleThreadedBlas&) = delete;
};

}  // namespace hyojo::registration

#include "mateq/blas_threads.h"

// OpenBLAS's thread control, resolved at load time when libopenblas is among the libraries the
// program loads (through liblapack.so.3 / libblas.so.3); null otherwise.
extern "C" void openblas_set_num_threads(int) __attribute__((weak));

namespace maglev::mateq {

bool use_single_threaded_blas() {
  if (openblas_set_num_threads == nullptr) return false;
  openblas_set_num_threads(1);
  return true;
}

}  // namespace maglev::mateq

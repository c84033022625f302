#pragma once
/// @file Single-threaded BLAS for the process. maglev's matrices are small (up to a few hundred
/// rows): a threaded OpenBLAS (Debian's default alternative, libopenblas0-pthread) spends more
/// time waking and spinning its threads than computing (sched_yield was a third of an H∞ synthesis
/// profile on 2 cores), and its results vary in the last bits with the thread count, which makes
/// a run depend on the machine. The command line and the benchmarks call this first.

namespace maglev::mateq {

/// Sets the BLAS behind LAPACK to one thread when it is OpenBLAS (found at run time: with another
/// BLAS nothing happens). Returns whether it was OpenBLAS.
bool use_single_threaded_blas();

}  // namespace maglev::mateq

#pragma once
/// @file The count of heap allocations made so far by the whole test program (any thread). The
/// global operator new/delete of the realtime test binary are replaced in
/// allocation_counter_test.cpp; tests compare the count before and after a scope.
#include <cstdint>

namespace maglev::rt::test {

std::int64_t allocation_count() noexcept;

}  // namespace maglev::rt::test

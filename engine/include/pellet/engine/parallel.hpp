#pragma once
/// @file parallel.hpp
/// The two parallel patterns pellet uses, both independent of the number of threads:
/// - forEachIndex: a loop whose iterations write disjoint entries (no reduction at all);
/// - deterministicSum: a reduction whose tree is fixed by a constant chunk size
///   (tbb::parallel_deterministic_reduce splits a range the same way whatever runs it), so
///   floating-point sums are bitwise reproducible.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <cstddef>

namespace pellet {

inline constexpr std::size_t kParallelGrain = 256;

template <class F> void forEachIndex(std::size_t n, F&& f)
{
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kParallelGrain),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i) f(i);
                      });
}

template <class T, class F> T deterministicSum(std::size_t n, F&& term)
{
    return tbb::parallel_deterministic_reduce(
        tbb::blocked_range<std::size_t>(0, n, kParallelGrain), T{},
        [&](const tbb::blocked_range<std::size_t>& r, T s) {
            for (std::size_t i = r.begin(); i != r.end(); ++i) s += term(i);
            return s;
        },
        [](T a, const T& b) { return a += b; });
}

} // namespace pellet

#pragma once
/// @file parallel.hpp
/// The parallel patterns pellet uses, all independent of the number of threads:
/// - forEachIndex / forEachRange: a loop whose iterations write disjoint entries (no reduction);
/// - deterministicReduce / deterministicSum: a reduction whose tree is fixed by a constant
///   chunk size (tbb::parallel_deterministic_reduce splits a range the same way whatever runs
///   it), so floating-point sums are bitwise reproducible;
/// - orderFreeReduce: a reduction whose join is exact in any order (max, and).
/// A range of at most `inlineMax` items runs inline, as one chunk: below it the scheduler's
/// fixed cost (waking the other workers, microseconds a call) exceeds what more cores save.
/// That size depends on the work per item: one chunk for the contact kernels, more for loops of
/// a few nanoseconds an item (kLightInlineMax; analysis/bench/results/2026-12-17-small-scenes.md).

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <cstddef>

namespace pellet {

inline constexpr std::size_t kParallelGrain = 256;
/// Loops of a few nanoseconds an item (the half kicks, body forces, the transposed gather).
inline constexpr std::size_t kLightInlineMax = 4096;
using IndexRange = tbb::blocked_range<std::size_t>;

/// body(range) for ranges that partition 0..n (how depends on the scheduler).
template <class F> void forEachRange(std::size_t n, F&& body, std::size_t inlineMax = kParallelGrain)
{
    if (n <= inlineMax)
        body(IndexRange(0, n, kParallelGrain));
    else
        tbb::parallel_for(IndexRange(0, n, kParallelGrain), body);
}

template <class F> void forEachIndex(std::size_t n, F&& f, std::size_t inlineMax = kParallelGrain)
{
    forEachRange(
        n,
        [&](const IndexRange& r) {
            for (std::size_t i = r.begin(); i != r.end(); ++i) f(i);
        },
        inlineMax);
}

/// body(range, partial) -> partial; join(a, b) -> a + b in a tree fixed by n alone (inline, a
/// plain sum in order, when n <= kParallelGrain, as the tree itself would be).
template <class T, class Body, class Join> T deterministicReduce(std::size_t n, T identity, Body&& body, Join&& join)
{
    if (n <= kParallelGrain) return body(IndexRange(0, n, kParallelGrain), identity);
    return tbb::parallel_deterministic_reduce(IndexRange(0, n, kParallelGrain), identity, body, join);
}

template <class T, class Body, class Join>
T orderFreeReduce(std::size_t n, T identity, Body&& body, Join&& join, std::size_t inlineMax = kParallelGrain)
{
    if (n <= inlineMax) return body(IndexRange(0, n, kParallelGrain), identity);
    return tbb::parallel_reduce(IndexRange(0, n, kParallelGrain), identity, body, join);
}

template <class T, class F> T deterministicSum(std::size_t n, F&& term)
{
    return deterministicReduce(
        n, T{},
        [&](const IndexRange& r, T s) {
            for (std::size_t i = r.begin(); i != r.end(); ++i) s += term(i);
            return s;
        },
        [](T a, const T& b) { return a += b; });
}

} // namespace pellet

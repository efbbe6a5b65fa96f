// Every parallel loop of knurl: tbb::parallel_for with the fork/join edges that ThreadSanitizer
// cannot see in Debian's uninstrumented oneTBB declared around it (thread_sanitizer.h), so TSan
// checks the bodies against each other and not against the caller's set-up before the loop or
// use of the results after it. Without -fsanitize=thread these are plain tbb::parallel_for calls.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "rasterizer/thread_sanitizer.h"

namespace knurl {

// body(subrange) over a split of `range` (a tbb::blocked_range), as `partitioner` splits it.
template <class Range, class Body, class... Partitioner>
void ParallelForRanges(const Range& range, const Body& body, const Partitioner&... partitioner) {
  ForkJoinEdges edges;
  const auto with_edges = [&](const Range& handed_over) {
    // TBB wrote this closure's copy and the subrange after Fork().
    ForkJoinEdges::BeginTbbReads();
    ForkJoinEdges& loop_edges = edges;
    const Body& loop_body = body;
    const Range subrange = handed_over;
    ForkJoinEdges::EndTbbReads();
    loop_edges.EnterBody();
    loop_body(subrange);
    loop_edges.LeaveBody();
  };
  edges.Fork();
  tbb::parallel_for(range, with_edges, partitioner...);
  edges.Join();
}

// body(index) for every index in [begin, end), in the subranges of ParallelForRanges (TBB's own
// index form would add its wrapper's reads before the body's edges; this one is the tested path).
template <class Index, class Body>
void ParallelFor(Index begin, Index end, const Body& body) {
  ParallelForRanges(tbb::blocked_range<Index>(begin, end), [&](const tbb::blocked_range<Index>& range) {
    for (Index i = range.begin(); i != range.end(); ++i) body(i);
  });
}

}  // namespace knurl

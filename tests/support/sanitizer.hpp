// Which build the suite runs in, and the sample sizes that follow from it.
//
// `make test` runs every case twice: in Release, and under AddressSanitizer +
// UndefinedBehaviorSanitizer (build-asan), where the simulation runs 20 to 60 times slower
// (the instrumentation keeps Eigen's small fixed-size operations from inlining). A case
// whose cost is its sample size (random pairs, frames, sets) takes its full size in
// Release and a smaller one under the sanitizers: the same code paths and the same
// assertions, over fewer draws. docs/RELIABILITY.md ("Where each case runs") lists them.
#pragma once

namespace anthesis::testing {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

// `release` in the Release suite, `sanitized` under the sanitizers.
inline constexpr int sample_size(int release, int sanitized) {
    return kSanitized ? sanitized : release;
}

}  // namespace anthesis::testing

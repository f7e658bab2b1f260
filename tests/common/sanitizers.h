#pragma once
// Whether this test binary runs under ASan (gcc: __SANITIZE_ADDRESS__, clang: __has_feature).
// Tests whose property needs one request to be much slower than another scale their work down
// under the sanitizers (about 100x slower) so they stay within their time limits; the property
// checked is the same.
#if defined(__SANITIZE_ADDRESS__)
#define CAIRN_UNDER_SANITIZERS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CAIRN_UNDER_SANITIZERS 1
#endif
#endif

namespace cairn::testing {
#ifdef CAIRN_UNDER_SANITIZERS
inline constexpr bool kUnderSanitizers = true;
#else
inline constexpr bool kUnderSanitizers = false;
#endif
}  // namespace cairn::testing

// Compiler helpers shared by every layer.
#pragma once

/// Forces inlining. Every helper in a header that per-ISA kernel TUs include must be
/// RS_INLINE (or a template instantiated inside the ISA namespace): a plain `inline`
/// function compiled in an AVX-512 TU can otherwise be the copy the linker keeps for
/// baseline callers too.
#define RS_INLINE inline __attribute__((always_inline))
#define RS_NOINLINE __attribute__((noinline))
#define RS_LIKELY(x) __builtin_expect(!!(x), 1)
#define RS_UNLIKELY(x) __builtin_expect(!!(x), 0)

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
/// Makes the compiler forget what it knows about the value of `var` (an empty asm that may
/// change it): stops loop-invariant motion from hoisting address arithmetic on it, which in the
/// traversal kernels turned a few base + index loads into dozens of spilled pointers.
#define RS_OPAQUE(var) asm("" : "+r"(var))

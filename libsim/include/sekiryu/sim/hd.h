#pragma once
// SK_HD marks a function compiled for host and device: one formula, one place.
// The particle loops rely on the pair body being inlined into the neighbour loop: with many
// physics specialisations in one translation unit the host compiler's growth limits would
// otherwise leave some of them as calls (measured: up to 2x slower on CPU).
#if defined(__CUDACC__)
#define SK_HD __host__ __device__ __forceinline__
#define SK_INLINE_LAMBDA
#else
#define SK_HD inline __attribute__((always_inline))
#define SK_INLINE_LAMBDA __attribute__((always_inline))
#endif

#pragma once
// SK_HD marks a function compiled for host and device: one formula, one place.
#if defined(__CUDACC__)
#define SK_HD __host__ __device__ __forceinline__
#define SK_HD_FN __host__ __device__
#else
#define SK_HD inline
#define SK_HD_FN
#endif

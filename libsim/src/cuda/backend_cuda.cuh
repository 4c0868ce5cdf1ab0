#pragma once
// CUDA backend: device buffers, loops as kernels (one thread per particle), CUB radix sort.
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <cub/device/device_radix_sort.cuh>
#include <cub/device/device_scan.cuh>
#include <cuda_runtime.h>

namespace sekiryu::detail {

inline void cuda_check(cudaError_t e, const char* what, const char* file, int line) {
  if (e != cudaSuccess)
    throw std::runtime_error(std::string("CUDA error in ") + what + " at " + file + ":" +
                             std::to_string(line) + ": " + cudaGetErrorString(e));
}
#define SK_CUDA(call) ::sekiryu::detail::cuda_check((call), #call, __FILE__, __LINE__)

template <class F>
__global__ void for_each_kernel(uint32_t n, F f) {
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) f(i);
}

template <class T, class F, class C>
__global__ void reduce_kernel(uint32_t n, T init, F f, C combine, T* partial) {
  extern __shared__ unsigned char smem_raw[];
  T* sm = reinterpret_cast<T*>(smem_raw);
  T acc = init;
  for (uint32_t i = blockIdx.x * blockDim.x + threadIdx.x; i < n; i += blockDim.x * gridDim.x)
    acc = combine(acc, f(i));
  sm[threadIdx.x] = acc;
  __syncthreads();
  for (unsigned s = blockDim.x / 2; s > 0; s >>= 1) {
    if (threadIdx.x < s) sm[threadIdx.x] = combine(sm[threadIdx.x], sm[threadIdx.x + s]);
    __syncthreads();
  }
  if (threadIdx.x == 0) partial[blockIdx.x] = sm[0];
}

__global__ inline void iota_kernel(uint32_t n, uint32_t* v) {
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) v[i] = i;
}

struct CudaBackend {
  static constexpr const char* name = "cuda";
  static constexpr int kBlock = 128;

  template <class T>
  class Buffer {
   public:
    Buffer() = default;
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;
    ~Buffer() { if (p_) cudaFree(p_); }
    void resize(size_t n) {
      if (p_) SK_CUDA(cudaFree(p_));
      p_ = nullptr;
      n_ = n;
      if (n) SK_CUDA(cudaMalloc(&p_, n * sizeof(T)));
    }
    T* data() { return p_; }
    const T* data() const { return p_; }
    size_t size() const { return n_; }
    bool empty() const { return size() == 0; }
    size_t bytes() const { return n_ * sizeof(T); }
   private:
    T* p_ = nullptr;
    size_t n_ = 0;
  };

  template <class F>
  static void for_each(uint32_t n, const F& f) {
    if (n == 0) return;
    for_each_kernel<<<(n + kBlock - 1) / kBlock, kBlock>>>(n, f);
    SK_CUDA(cudaGetLastError());
  }

  template <class T, class F, class C>
  T reduce(uint32_t n, T init, const F& f, const C& combine) {
    constexpr int threads = 256, blocks = 264;
    partial_.resize(blocks * sizeof(T));
    reduce_kernel<<<blocks, threads, threads * sizeof(T)>>>(n, init, f, combine,
                                                            reinterpret_cast<T*>(partial_.data()));
    SK_CUDA(cudaGetLastError());
    std::vector<T> host(blocks);
    SK_CUDA(cudaMemcpy(host.data(), partial_.data(), blocks * sizeof(T), cudaMemcpyDeviceToHost));
    T r = init;
    for (const T& p : host) r = combine(r, p);
    return r;
  }

  // Radix sort on the bits the grid needs (keys <= nkeys); sorted keys back in keys, perm[new] = old.
  void sort(uint32_t* keys, uint32_t* perm, uint32_t n, uint32_t nkeys) {
    if (n == 0) return;  // every particle left (outflow): a zero-block launch is an error
    if (keys_alt_.size() < n) { keys_alt_.resize(n); vals_.resize(n); }
    iota_kernel<<<(n + kBlock - 1) / kBlock, kBlock>>>(n, vals_.data());
    SK_CUDA(cudaGetLastError());
    int bits = 1;
    while (bits < 32 && (uint64_t(1) << bits) <= uint64_t(nkeys)) ++bits;
    size_t need = 0;
    SK_CUDA(cub::DeviceRadixSort::SortPairs(nullptr, need, keys, keys_alt_.data(), vals_.data(), perm,
                                            int(n), 0, bits));
    if (temp_.size() < need) temp_.resize(need);
    size_t have = temp_.size();
    SK_CUDA(cub::DeviceRadixSort::SortPairs(temp_.data(), have, keys, keys_alt_.data(), vals_.data(),
                                            perm, int(n), 0, bits));
    SK_CUDA(cudaMemcpyAsync(keys, keys_alt_.data(), size_t(n) * sizeof(uint32_t), cudaMemcpyDeviceToDevice));
  }
  // a[k] <- sum of a[0..k), in place (CUB scans in place when input and output are one array):
  // the cell index's column offsets.
  void exclusive_scan(uint32_t* a, uint32_t n) {
    if (n == 0) return;
    size_t need = 0;
    SK_CUDA(cub::DeviceScan::ExclusiveSum(nullptr, need, a, a, int(n)));
    if (temp_.size() < need) temp_.resize(need);
    size_t have = temp_.size();
    SK_CUDA(cub::DeviceScan::ExclusiveSum(temp_.data(), have, a, a, int(n)));
  }
  size_t scratch_bytes() const { return keys_alt_.bytes() + vals_.bytes() + temp_.bytes() + partial_.bytes(); }

  template <class T>
  static void upload(T* dst, const T* src, size_t n) {
    SK_CUDA(cudaMemcpy(dst, src, n * sizeof(T), cudaMemcpyHostToDevice));
  }
  template <class T>
  static void download(T* dst, const T* src, size_t n) {
    SK_CUDA(cudaMemcpy(dst, src, n * sizeof(T), cudaMemcpyDeviceToHost));
  }
  template <class T>
  static void copy(T* dst, const T* src, size_t n) {
    SK_CUDA(cudaMemcpyAsync(dst, src, n * sizeof(T), cudaMemcpyDeviceToDevice));
  }
  template <class T>
  static T read(const T* src) {
    T v;
    SK_CUDA(cudaMemcpy(&v, src, sizeof(T), cudaMemcpyDeviceToHost));
    return v;
  }
  static void sync() { SK_CUDA(cudaDeviceSynchronize()); }

 private:
  Buffer<uint32_t> keys_alt_, vals_;
  Buffer<unsigned char> temp_, partial_;
};

}  // namespace sekiryu::detail

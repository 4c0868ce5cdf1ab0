#pragma once
// OpenMP backend: buffers in host memory, loops as parallel for.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include <omp.h>

namespace sekiryu::detail {

struct CpuBackend {
  static constexpr const char* name = "cpu";
  // Loops over fewer items run on the calling thread: a parallel region's wake-up and barriers
  // cost more than such a loop's work, and far more on a busy machine (a 136-particle scene took
  // 13.8 s on 2 threads of a loaded 2-core machine, 0.87 s on 1; issue 39).
  static constexpr uint32_t kSerialBelow = 1024;

  template <class T>
  class Buffer {
   public:
    void resize(size_t n) { v_.resize(n); }
    T* data() { return v_.data(); }
    const T* data() const { return v_.data(); }
    size_t size() const { return v_.size(); }
    bool empty() const { return size() == 0; }
    size_t bytes() const { return v_.size() * sizeof(T); }
   private:
    std::vector<T> v_;
  };

  template <class F>
  static void for_each(uint32_t n, const F& f) {
#pragma omp parallel for schedule(static, 512) if (n >= kSerialBelow)
    for (int64_t i = 0; i < int64_t(n); ++i) f(uint32_t(i));
  }

  template <class T, class F, class C>
  static T reduce(uint32_t n, T init, const F& f, const C& combine) {
    const int nt = omp_get_max_threads();
    std::vector<T> part(size_t(nt), init);
#pragma omp parallel if (n >= kSerialBelow)
    {
      T acc = init;
#pragma omp for schedule(static) nowait
      for (int64_t i = 0; i < int64_t(n); ++i) acc = combine(acc, f(uint32_t(i)));
      part[size_t(omp_get_thread_num())] = acc;
    }
    T r = init;
    for (const T& p : part) r = combine(r, p);
    return r;
  }

  // Stable counting sort by key (keys <= nkeys; nkeys marks a particle outside): O(n + nkeys).
  // Writes sorted keys back and perm[new] = old.
  void sort(uint32_t* keys, uint32_t* perm, uint32_t n, uint32_t nkeys) {
    count_.assign(size_t(nkeys) + 2, 0);
    for (uint32_t i = 0; i < n; ++i) ++count_[std::min(keys[i], nkeys) + 1];
    for (size_t k = 1; k < count_.size(); ++k) count_[k] += count_[k - 1];
    for (uint32_t i = 0; i < n; ++i) perm[count_[std::min(keys[i], nkeys)]++] = i;
    tmp_.resize(n);
    for (uint32_t i = 0; i < n; ++i) tmp_[i] = keys[perm[i]];
    std::memcpy(keys, tmp_.data(), size_t(n) * sizeof(uint32_t));
  }
  // a[k] <- sum of a[0..k), in place: serial, since it runs over the grid's columns, a pass that
  // costs little next to the particle loops.
  static void exclusive_scan(uint32_t* a, uint32_t n) {
    uint32_t s = 0;
    for (uint32_t k = 0; k < n; ++k) {
      const uint32_t v = a[k];
      a[k] = s;
      s += v;
    }
  }
  size_t scratch_bytes() const { return (count_.capacity() + tmp_.capacity()) * sizeof(uint32_t); }

  template <class T>
  static void upload(T* dst, const T* src, size_t n) { std::memcpy(dst, src, n * sizeof(T)); }
  template <class T>
  static void download(T* dst, const T* src, size_t n) { std::memcpy(dst, src, n * sizeof(T)); }
  template <class T>
  static void copy(T* dst, const T* src, size_t n) { std::memcpy(dst, src, n * sizeof(T)); }
  template <class T>
  static T read(const T* src) { return *src; }
  static void sync() {}

 private:
  std::vector<uint32_t> count_, tmp_;
};

}  // namespace sekiryu::detail

#pragma once
#include <cmath>
#include <cstdint>
#include "sekiryu/sim/hd.h"

namespace sekiryu {

// Small fixed-size vectors usable in device code. Positions are double (kilometre scenes,
// millimetre steps, METHOD.md "precision"); pair differences and everything else are float.
template <class T>
struct Vec3 {
  T x, y, z;
  SK_HD Vec3& operator+=(const Vec3& o) { x += o.x; y += o.y; z += o.z; return *this; }
  SK_HD Vec3& operator-=(const Vec3& o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
  SK_HD Vec3& operator*=(T s) { x *= s; y *= s; z *= s; return *this; }
};
using Vec3f = Vec3<float>;
using Vec3d = Vec3<double>;

template <class T> SK_HD Vec3<T> operator+(Vec3<T> a, const Vec3<T>& b) { return a += b; }
template <class T> SK_HD Vec3<T> operator-(Vec3<T> a, const Vec3<T>& b) { return a -= b; }
template <class T> SK_HD Vec3<T> operator*(Vec3<T> a, T s) { return a *= s; }
template <class T> SK_HD Vec3<T> operator*(T s, Vec3<T> a) { return a *= s; }
template <class T> SK_HD T dot(const Vec3<T>& a, const Vec3<T>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T> SK_HD T norm2(const Vec3<T>& a) { return dot(a, a); }
SK_HD Vec3f to_float(const Vec3d& a) { return {float(a.x), float(a.y), float(a.z)}; }
SK_HD Vec3d to_double(const Vec3f& a) { return {double(a.x), double(a.y), double(a.z)}; }
SK_HD double component(const Vec3d& a, int k) { return k == 0 ? a.x : (k == 1 ? a.y : a.z); }

}  // namespace sekiryu

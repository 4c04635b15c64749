//! Second-order forward-mode automatic differentiation ("hyper-dual" jets).
//!
//! A [`Jet<N>`] carries a value, its gradient and its (symmetric, full-storage) Hessian with
//! respect to `N` seed variables. The element energies in [`crate::shell`] are written once,
//! generically over [`Real`], and evaluated either with `f64` (energy only) or with jets
//! (energy, gradient and Hessian). The jets are used on small, nested variable sets (9 or 12
//! variables, see [`crate::shell`]) so that the cost stays a few tens of kflops per element.
//!
//! Rules (standard calculus): for a product `h(ab) = a h(b) + b h(a) + ga gbᵀ + gb gaᵀ`; for a
//! unary function `f(a)`: `g = f' ga`, `H = f' Ha + f'' ga gaᵀ`.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// Scalar type over which the energies are generic: `f64` or a [`Jet`].
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Mul<f64, Output = Self>
{
    /// A constant (zero derivatives).
    fn cst(v: f64) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// The value, derivatives dropped.
    fn val(&self) -> f64;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
}

impl Real for f64 {
    #[inline]
    fn cst(v: f64) -> Self {
        v
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn val(&self) -> f64 {
        *self
    }
    #[inline]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        f64::cos(self)
    }
}

/// Value, gradient and Hessian with respect to `N` variables.
#[derive(Clone, Copy, Debug)]
pub struct Jet<const N: usize> {
    /// value
    pub v: f64,
    /// gradient
    pub g: [f64; N],
    /// Hessian (full symmetric storage)
    pub h: [[f64; N]; N],
}

impl<const N: usize> Jet<N> {
    /// The seed variable number `i` with value `v`.
    #[inline]
    pub fn var(v: f64, i: usize) -> Self {
        let mut j = Self::cst(v);
        j.g[i] = 1.0;
        j
    }
    /// Re-expresses a jet over `M` variables as one over `N` variables, variable `k` of the
    /// source becoming variable `map[k]` of the target.
    #[inline]
    pub fn lift<const M: usize>(src: &Jet<M>, map: &[usize; M]) -> Self {
        let mut j = Self::cst(src.v);
        for a in 0..M {
            j.g[map[a]] = src.g[a];
            for b in a..M {
                let (x, y) = if map[a] <= map[b] {
                    (map[a], map[b])
                } else {
                    (map[b], map[a])
                };
                j.h[x][y] = src.h[a][b];
            }
        }
        j
    }
    /// Copies the upper triangle of the Hessian to the lower one. Arithmetic only maintains
    /// the upper triangle (`h[a][b]`, `b >= a`); call this before reading `h` in full.
    #[inline]
    pub fn symmetrize(&mut self) {
        for a in 0..N {
            for b in 0..a {
                self.h[a][b] = self.h[b][a];
            }
        }
    }
    #[inline]
    fn unary(self, f: f64, df: f64, d2f: f64) -> Self {
        let mut r = Self::cst(f);
        for a in 0..N {
            r.g[a] = df * self.g[a];
        }
        for a in 0..N {
            let ga = d2f * self.g[a];
            for b in a..N {
                r.h[a][b] = df * self.h[a][b] + ga * self.g[b];
            }
        }
        r
    }
}

impl<const N: usize> Real for Jet<N> {
    #[inline]
    fn cst(v: f64) -> Self {
        Jet {
            v,
            g: [0.0; N],
            h: [[0.0; N]; N],
        }
    }
    #[inline]
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.unary(s, 0.5 / s, -0.25 / (s * self.v))
    }
    #[inline]
    fn val(&self) -> f64 {
        self.v
    }
    #[inline]
    fn sin(self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.unary(s, c, -s)
    }
    #[inline]
    fn cos(self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.unary(c, -s, -c)
    }
}

impl<const N: usize> Add for Jet<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: Self) -> Self {
        self.v += o.v;
        for a in 0..N {
            self.g[a] += o.g[a];
            for b in a..N {
                self.h[a][b] += o.h[a][b];
            }
        }
        self
    }
}
impl<const N: usize> Sub for Jet<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: Self) -> Self {
        self.v -= o.v;
        for a in 0..N {
            self.g[a] -= o.g[a];
            for b in a..N {
                self.h[a][b] -= o.h[a][b];
            }
        }
        self
    }
}
impl<const N: usize> Neg for Jet<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self * -1.0
    }
}
impl<const N: usize> Add<f64> for Jet<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: f64) -> Self {
        self.v += o;
        self
    }
}
impl<const N: usize> Mul<f64> for Jet<N> {
    type Output = Self;
    #[inline]
    fn mul(mut self, o: f64) -> Self {
        self.v *= o;
        for a in 0..N {
            self.g[a] *= o;
            for b in a..N {
                self.h[a][b] *= o;
            }
        }
        self
    }
}
impl<const N: usize> Mul for Jet<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let mut r = Self::cst(self.v * o.v);
        for a in 0..N {
            r.g[a] = self.v * o.g[a] + o.v * self.g[a];
        }
        for a in 0..N {
            let (sa, oa) = (self.g[a], o.g[a]);
            for b in a..N {
                r.h[a][b] = self.v * o.h[a][b] + o.v * self.h[a][b] + sa * o.g[b] + oa * self.g[b];
            }
        }
        r
    }
}
impl<const N: usize> Div for Jet<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.v;
        let r = o.unary(inv, -inv * inv, 2.0 * inv * inv * inv);
        self * r
    }
}

/// 3-vector helpers, generic over [`Real`].
pub mod v3 {
    use super::Real;
    /// a - b
    #[inline]
    pub fn sub<T: Real>(a: [T; 3], b: [T; 3]) -> [T; 3] {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    }
    /// a + b
    #[inline]
    pub fn add<T: Real>(a: [T; 3], b: [T; 3]) -> [T; 3] {
        [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
    }
    /// a · b
    #[inline]
    pub fn dot<T: Real>(a: [T; 3], b: [T; 3]) -> T {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }
    /// a × b
    #[inline]
    pub fn cross<T: Real>(a: [T; 3], b: [T; 3]) -> [T; 3] {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }
    /// a / |a|
    #[inline]
    pub fn normalize<T: Real>(a: [T; 3]) -> [T; 3] {
        let inv = T::cst(1.0) / dot(a, a).sqrt();
        [a[0] * inv, a[1] * inv, a[2] * inv]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f<T: Real>(x: T, y: T) -> T {
        (x * y + x * x * 3.0).sqrt() / (y + 2.0) + x.sin() * y.cos()
    }

    #[test]
    fn jet_matches_finite_differences() {
        let (x, y) = (0.7, 1.3);
        let mut j = f(Jet::<2>::var(x, 0), Jet::<2>::var(y, 1));
        j.symmetrize();
        let e = 1e-5;
        let gx = (f(x + e, y) - f(x - e, y)) / (2.0 * e);
        let gy = (f(x, y + e) - f(x, y - e)) / (2.0 * e);
        assert!((j.g[0] - gx).abs() < 1e-8 && (j.g[1] - gy).abs() < 1e-8);
        let hxy =
            (f(x + e, y + e) - f(x + e, y - e) - f(x - e, y + e) + f(x - e, y - e)) / (4.0 * e * e);
        assert!((j.h[0][1] - hxy).abs() < 1e-5);
        assert!((j.h[0][1] - j.h[1][0]).abs() < 1e-14);
    }
}

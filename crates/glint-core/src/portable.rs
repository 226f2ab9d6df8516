//! f64 sines and cosines with the same bits on every platform: libm's (the Rust port of
//! musl's, ≤ 1 ulp), where the platform's own (glibc natively, a bundled libm in wasm) may
//! differ in the last bit. The SH projection's tables, the lat-long directions and the
//! error report's Fibonacci normals use them, so the web page's bake writes the bytes
//! `glint bake` writes (the browser test checks it).

/// (sin x, cos x).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// cos x.
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

#[cfg(test)]
mod tests {
    #[test]
    fn within_an_ulp_of_the_platforms() {
        for i in 0..10_000 {
            let x = (i as f64 - 5000.0) * 0.0013;
            let (s, c) = super::sin_cos(x);
            assert!(
                (s - x.sin()).abs() <= f64::EPSILON * x.sin().abs().max(1e-300),
                "{x}"
            );
            assert!(
                (c - x.cos()).abs() <= f64::EPSILON * x.cos().abs().max(1e-300),
                "{x}"
            );
            assert_eq!(super::cos(x), c);
        }
    }
}

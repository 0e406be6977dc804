//! The transcendental functions of the core, from the `libm` crate (a port of musl's libm) on
//! every target, so that the native build and the wasm build compute bit-identical results
//! (the platform libm natively, e.g. glibc, and Rust's wasm libm differ in the last bits).
//! Use `x.l_sin()` etc. (an extension trait: inherent `f64` methods cannot be overridden).

#[allow(dead_code)]
pub(crate) trait Libm: Sized {
    fn l_sin(self) -> Self;
    fn l_cos(self) -> Self;
    fn l_sin_cos(self) -> (Self, Self);
    fn l_tan(self) -> Self;
    fn l_asin(self) -> Self;
    fn l_acos(self) -> Self;
    fn l_atan(self) -> Self;
    fn l_atan2(self, x: Self) -> Self;
    fn l_exp(self) -> Self;
    fn l_ln(self) -> Self;
    fn l_log10(self) -> Self;
    fn l_powf(self, e: Self) -> Self;
    fn l_hypot(self, y: Self) -> Self;
    fn l_cbrt(self) -> Self;
}

impl Libm for f64 {
    fn l_sin(self) -> f64 {
        libm::sin(self)
    }
    fn l_cos(self) -> f64 {
        libm::cos(self)
    }
    fn l_sin_cos(self) -> (f64, f64) {
        libm::sincos(self)
    }
    fn l_tan(self) -> f64 {
        libm::tan(self)
    }
    fn l_asin(self) -> f64 {
        libm::asin(self)
    }
    fn l_acos(self) -> f64 {
        libm::acos(self)
    }
    fn l_atan(self) -> f64 {
        libm::atan(self)
    }
    fn l_atan2(self, x: f64) -> f64 {
        libm::atan2(self, x)
    }
    fn l_exp(self) -> f64 {
        libm::exp(self)
    }
    fn l_ln(self) -> f64 {
        libm::log(self)
    }
    fn l_log10(self) -> f64 {
        libm::log10(self)
    }
    fn l_powf(self, e: f64) -> f64 {
        libm::pow(self, e)
    }
    fn l_hypot(self, y: f64) -> f64 {
        libm::hypot(self, y)
    }
    fn l_cbrt(self) -> f64 {
        libm::cbrt(self)
    }
}

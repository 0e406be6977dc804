//! Small statistics helpers: the standard normal quantile for the w-test's critical value, and
//! the χ² quantile for the global test (formats.md 1.1 "HTML report").

#[allow(unused_imports)]
use crate::fm::Libm;
/// `Φ⁻¹(p)`, the standard normal quantile, by Wichura's algorithm AS 241 (PPND16), accurate to
/// about 1e-16 relative. Returns ±∞ at 0 and 1 and NaN outside [0, 1].
pub fn normal_quantile(p: f64) -> f64 {
    if !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    if p == 0.0 {
        return f64::NEG_INFINITY;
    }
    if p == 1.0 {
        return f64::INFINITY;
    }
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        let r = 0.180625 - q * q;
        return q * poly(&A, r) / poly(&B, r);
    }
    let r = if q < 0.0 { p } else { 1.0 - p };
    let r = (-r.l_ln()).sqrt();
    let x = if r <= 5.0 {
        let r = r - 1.6;
        poly(&C, r) / poly(&D, r)
    } else {
        let r = r - 5.0;
        poly(&E, r) / poly(&F, r)
    };
    if q < 0.0 {
        -x
    } else {
        x
    }
}

fn poly(c: &[f64; 8], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * x + k)
}

// AS 241's published coefficients, kept digit for digit.
#[allow(clippy::excessive_precision)]
const A: [f64; 8] = [
    3.387_132_872_796_366_5,
    133.141_667_891_784_38,
    1_971.590_950_306_551_3,
    13_731.693_765_509_461,
    45_921.953_931_549_87,
    67_265.770_927_008_7,
    33_430.575_583_588_13,
    2_509.080_928_730_122_7,
];
const B: [f64; 8] = [
    1.0,
    42.313_330_701_600_91,
    687.187_007_492_057_9,
    5_394.196_021_424_751,
    21_213.794_301_586_597,
    39_307.895_800_092_71,
    28_729.085_735_721_943,
    5_226.495_278_852_545,
];
const C: [f64; 8] = [
    1.423_437_110_749_683_5,
    4.630_337_846_156_546,
    5.769_497_221_460_691,
    3.647_848_324_763_204_5,
    1.270_458_252_452_368_4,
    0.241_780_725_177_450_6,
    0.022_723_844_989_269_184,
    7.745_450_142_783_414e-4,
];
const D: [f64; 8] = [
    1.0,
    2.053_191_626_637_759,
    1.676_384_830_183_803_8,
    0.689_767_334_985_1,
    0.148_103_976_427_480_08,
    0.015_198_666_563_616_457,
    5.475_938_084_995_345e-4,
    1.050_750_071_644_416_9e-9,
];
const E: [f64; 8] = [
    6.657_904_643_501_103,
    5.463_784_911_164_114,
    1.784_826_539_917_291_3,
    0.296_560_571_828_504_9,
    0.026_532_189_526_576_124,
    0.001_242_660_947_388_078_4,
    2.711_555_568_743_487_6e-5,
    2.010_334_399_292_288_1e-7,
];
const F: [f64; 8] = [
    1.0,
    0.599_832_206_555_888,
    0.136_929_880_922_735_8,
    0.014_875_361_290_850_615,
    7.868_691_311_456_133e-4,
    1.846_318_317_510_054_8e-5,
    1.421_511_758_316_446e-7,
    2.043_131_102_901_080_5e-15,
];

/// The regularised incomplete gamma functions `(P(a, x), Q(a, x)) = (γ(a, x), Γ(a, x)) / Γ(a)`,
/// `a > 0`, by the power series for `x < a + 1` and Legendre's continued fraction (modified
/// Lentz) otherwise (Abramowitz & Stegun 6.5.29 and 6.5.31; Numerical Recipes §6.2). The tail
/// that is computed directly keeps its full relative precision.
pub fn gamma_pq(a: f64, x: f64) -> (f64, f64) {
    if !(a > 0.0) || x.is_nan() {
        return (f64::NAN, f64::NAN);
    }
    if x <= 0.0 {
        return (0.0, 1.0);
    }
    if x == f64::INFINITY {
        return (1.0, 0.0);
    }
    let front = (a * x.l_ln() - x - libm::lgamma(a)).l_exp();
    if x < a + 1.0 {
        let (mut term, mut sum, mut n) = (1.0 / a, 1.0 / a, a);
        for _ in 0..10_000 {
            n += 1.0;
            term *= x / n;
            sum += term;
            if term < sum * 1e-17 {
                break;
            }
        }
        let p = sum * front;
        (p, 1.0 - p)
    } else {
        const TINY: f64 = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / TINY;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < TINY {
                d = TINY;
            }
            c = b + an / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < 1e-16 {
                break;
            }
        }
        let q = front * h;
        (1.0 - q, q)
    }
}

/// `χ²_p(k)`: the `p`-quantile of the χ² distribution with `k` degrees of freedom (the `x` with
/// `P(k/2, x/2) = p`). Newton's method in `ln x` on the logarithm of the smaller tail (both tails
/// are log-concave in `ln x`, so the damped iteration cannot cycle), started from the
/// Wilson–Hilferty approximation. Accurate to about 1e-13 relative; checked against the
/// closed forms for k = 1 (`Φ⁻¹((1+p)/2)²`) and k = 2 (`−2 ln(1−p)`) and against the NIST
/// table (Engineering Statistics Handbook 1.3.6.7.4). NaN for p outside (0, 1) or k ≤ 0.
pub fn chi2_quantile(p: f64, k: f64) -> f64 {
    if !(p > 0.0 && p < 1.0 && k > 0.0) {
        return f64::NAN;
    }
    let a = k / 2.0;
    let lower = p <= 0.5;
    let target = if lower { p.l_ln() } else { (1.0 - p).l_ln() };
    // Wilson–Hilferty start (in units of x/2), or the lower tail's leading term x^a / Γ(a+1).
    let z = normal_quantile(p);
    let c = 2.0 / (9.0 * k);
    let wh = 1.0 - c + z * c.sqrt();
    let mut y = if wh > 0.0 {
        (k * wh * wh * wh / 2.0).l_ln()
    } else {
        (p.l_ln() + libm::lgamma(a + 1.0)) / a
    };
    let lg = libm::lgamma(a);
    for _ in 0..200 {
        let x = y.l_exp();
        let (pp, qq) = gamma_pq(a, x);
        let tail = if lower { pp } else { qq };
        if !(tail > 0.0) {
            // Far out in the tail where it underflows: step back towards the centre.
            y += if lower { 1.0 } else { -1.0 };
            continue;
        }
        // d tail / d ln x = ± x f(x) with f the gamma(a) density.
        let xf = (a * y - x - lg).l_exp();
        let slope = if lower { xf / pp } else { -xf / qq };
        let step = ((target - tail.l_ln()) / slope).clamp(-2.0, 2.0);
        y += step;
        if step.abs() < 1e-15 * y.abs().max(1.0) {
            break;
        }
    }
    2.0 * y.l_exp()
}

#[cfg(test)]
mod tests {
    use super::{chi2_quantile, normal_quantile};

    #[test]
    fn chi2_against_closed_forms_and_the_nist_table() {
        // k = 1: χ² = z² with z = Φ⁻¹((1+p)/2); k = 2: χ² = −2 ln(1−p) (exponential).
        for p in [1e-4, 0.0005, 0.025, 0.3, 0.5, 0.9, 0.975, 0.9995, 0.999999] {
            let z = normal_quantile((1.0 + p) / 2.0);
            let rel = |a: f64, b: f64| ((a - b) / b).abs();
            assert!(rel(chi2_quantile(p, 1.0), z * z) < 1e-11, "k=1 p={p}");
            assert!(
                rel(chi2_quantile(p, 2.0), -2.0 * (-p).ln_1p()) < 1e-12,
                "k=2 p={p}"
            );
        }
        // NIST/SEMATECH e-Handbook 1.3.6.7.4, 3 decimals: (p, k, value).
        let table = [
            (0.999, 1.0, 10.828),
            (0.999, 2.0, 13.816),
            (0.999, 5.0, 20.515),
            (0.001, 5.0, 0.210),
            (0.975, 5.0, 12.833),
            (0.025, 5.0, 0.831),
            (0.999, 10.0, 29.588),
            (0.001, 10.0, 1.479),
            (0.95, 10.0, 18.307),
            (0.05, 10.0, 3.940),
            (0.999, 30.0, 59.703),
            (0.001, 30.0, 11.588),
            (0.95, 100.0, 124.342),
            (0.05, 100.0, 77.929),
        ];
        for (p, k, v) in table {
            let got = chi2_quantile(p, k);
            assert!(
                (got - v).abs() <= 0.0005 + 1e-9,
                "chi2({p}, {k}) = {got}, table {v}"
            );
        }
        assert!(chi2_quantile(0.0, 3.0).is_nan() && chi2_quantile(0.5, 0.0).is_nan());
    }

    #[test]
    fn known_quantiles() {
        // Reference values from tables of the standard normal distribution.
        assert!((normal_quantile(0.9995) - 3.290_526_731_491_926).abs() < 1e-12);
        assert!((normal_quantile(0.975) - 1.959_963_984_540_054).abs() < 1e-12);
        assert!((normal_quantile(0.5)).abs() < 1e-16);
        assert!((normal_quantile(1e-10) + 6.361_340_902_404_056).abs() < 1e-9);
        assert!(normal_quantile(1.5).is_nan());
    }
}

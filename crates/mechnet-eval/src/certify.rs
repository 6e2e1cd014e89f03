//! Poles checked against the exact characteristic polynomial, so that no pole is printed that
//! f64 got wrong.
//!
//! For approximations z₁…zₙ of the roots of a degree-n polynomial p with leading coefficient
//! a, the Weierstrass corrections Wᵢ = p(zᵢ) / (a ∏_{j≠i}(zᵢ − zⱼ)) make p's roots the
//! eigenvalues of diag(z) − W·1ᵀ, so by Gershgorin every root lies in a disk |z − zᵢ| ≤ n|Wᵢ|,
//! and a connected group of k disks holds exactly k roots. p(zᵢ) is evaluated exactly (each
//! zᵢ is a binary fraction) and only the logarithms of the sizes are taken in f64, so a
//! certificate holds whatever the polynomial's dynamic range.

use mechnet_algebra::{BigInt, ZPoly};
use num_complex::Complex64;
use num_traits::{Signed, Zero};

/// Largest radius of a pole's inclusion disk, relative to the pole's size, that is accepted:
/// a certified pole is right to about six significant digits.
pub const POLE_TOLERANCE: f64 = 1e-6;

/// The relative radius n|Wᵢ|/|zᵢ| of each approximation's inclusion disk (absolute where
/// zᵢ = 0), for the roots of `p`; `zs` must have one entry per root (p's degree).
pub fn inclusion_radii(p: &ZPoly, zs: &[Complex64]) -> Vec<f64> {
    let n = zs.len();
    debug_assert_eq!(p.degree(), Some(n));
    let log_lead = log2_abs_int(&p.leading());
    (0..n)
        .map(|i| {
            let mut log_den = log_lead;
            for (j, zj) in zs.iter().enumerate() {
                if j != i {
                    let d = zs[i] - zj;
                    if d == Complex64::zero() {
                        return f64::INFINITY; // two equal approximations: no certificate
                    }
                    log_den += d.norm().log2();
                }
            }
            let log_value = log2_abs_at(p, zs[i]);
            let log_size = if zs[i] == Complex64::zero() { 0.0 } else { zs[i].norm().log2() };
            let log_radius = (n as f64).log2() + log_value - log_den - log_size;
            if log_radius > 1000.0 { f64::INFINITY } else { log_radius.exp2() }
        })
        .collect()
}

/// log₂ |p(z)|, evaluated exactly: z = (X + iY)/2^e with integers X, Y, and
/// p(z)·2^{e·n} = Σ c_k (X + iY)^k 2^{e(n−k)} by Horner's rule in integers.
fn log2_abs_at(p: &ZPoly, z: Complex64) -> f64 {
    let (x, ex) = binary_fraction(z.re);
    let (y, ey) = binary_fraction(z.im);
    let e = ex.max(ey);
    let (x, y) = (x << (e - ex), y << (e - ey));
    let c = p.coeffs();
    let n = c.len() - 1;
    let (mut a, mut b) = (c[n].clone(), BigInt::zero());
    for k in (0..n).rev() {
        let shifted = &c[k] << (e * (n - k) as u64);
        let next_a = &a * &x - &b * &y + shifted;
        b = &a * &y + &b * &x;
        a = next_a;
    }
    if a.is_zero() && b.is_zero() {
        return f64::NEG_INFINITY;
    }
    // log₂ √(a² + b²) to within a fraction of a bit, then the scale 2^{e·n} taken out.
    let (la, lb) = (log2_abs_int(&a), log2_abs_int(&b));
    let (hi, lo) = if la >= lb { (la, lb) } else { (lb, la) };
    hi + 0.5 * (1.0 + (2.0 * (lo - hi)).exp2()).log2() - (e * n as u64) as f64
}

/// x = m / 2^e with m an integer and e ≥ 0, exactly.
fn binary_fraction(x: f64) -> (BigInt, u64) {
    if x == 0.0 {
        return (BigInt::zero(), 0);
    }
    let bits = x.to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as i64;
    let mantissa = if exponent == 0 { bits & ((1 << 52) - 1) } else { (bits & ((1 << 52) - 1)) | (1 << 52) };
    // x = ±mantissa · 2^(exponent − 1075).
    let power = exponent.max(1) - 1075;
    let m = BigInt::from(mantissa) * if x < 0.0 { -1 } else { 1 };
    if power >= 0 { (m << power as u64, 0) } else { (m, (-power) as u64) }
}

/// log₂ |m| for a non-zero integer of any size, to about 1e-15 relative.
fn log2_abs_int(m: &BigInt) -> f64 {
    if m.is_zero() {
        return f64::NEG_INFINITY;
    }
    let bits = m.bits();
    let shift = bits.saturating_sub(63);
    let top: BigInt = m.abs() >> shift;
    let top = u64::try_from(top).unwrap_or(u64::MAX) as f64;
    top.log2() + shift as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poly(c: &[i64]) -> ZPoly {
        ZPoly::new(c.iter().map(|&x| BigInt::from(x)).collect())
    }

    #[test]
    fn good_approximations_certify_and_bad_ones_do_not() {
        // (s + 1)(s + 2)(s² + 2s + 5) = s⁴ + 5s³ + 13s² + 19s + 10.
        let p = poly(&[10, 19, 13, 5, 1]);
        let roots = [
            Complex64::new(-1.0, 0.0),
            Complex64::new(-2.0, 0.0),
            Complex64::new(-1.0, 2.0),
            Complex64::new(-1.0, -2.0),
        ];
        assert!(inclusion_radii(&p, &roots).iter().all(|&r| r == 0.0));
        let near: Vec<Complex64> = roots.iter().map(|z| z * (1.0 + 1e-9)).collect();
        let r = inclusion_radii(&p, &near);
        assert!(r.iter().all(|&r| r > 1e-10 && r < 1e-8), "{r:?}");
        let off = [roots[0], roots[1], roots[2], Complex64::new(1.0, -2.0)];
        assert!(inclusion_radii(&p, &off)[3] > 0.5);
    }

    #[test]
    fn huge_coefficients_are_no_obstacle() {
        // (s + 10¹⁵⁰)(s + 1): the exact values far beyond f64's squares.
        let big = BigInt::from(10).pow(150);
        let p = ZPoly::new(vec![big.clone(), big + 1, BigInt::from(1)]);
        let r = inclusion_radii(&p, &[Complex64::new(-1e150, 0.0), Complex64::new(-1.0, 0.0)]);
        assert!(r.iter().all(|&r| r < 1e-15), "{r:?}");
    }

    #[test]
    fn binary_fractions_are_exact() {
        for x in [1.5, -0.1, 3e-300, 1e300, f64::MIN_POSITIVE / 4.0] {
            let (m, e) = binary_fraction(x);
            let back = mechnet_algebra::BigRational::new(m, BigInt::from(1) << e);
            assert_eq!(back, mechnet_algebra::BigRational::from_float(x).unwrap(), "{x}");
        }
    }
}

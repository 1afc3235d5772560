//! Taylor expansion of a scalar function about an operating value (4-225 … 4-228), with the
//! terms up to third order from num-dual's `Dual3_64`.

use num_dual::Dual3_64;

use crate::error::{Error, Result, check_finite};

/// The Taylor coefficients `c_i = f⁽ⁱ⁾(x0) / i!` (4-226), `i = 0 … 3`, of a scalar function
/// about the operating value `x0`:
/// `f(x) = c_0 + c_1 Δx + c_2 Δx² + c_3 Δx³ + …`, `Δx = x − x0` (4-225, 4-227).
///
/// The linearisation (4-228) keeps the first two terms; the next two estimate what that
/// leaves out, `f(x) − (c_0 + c_1 Δx) ≈ c_2 Δx² + c_3 Δx³`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Taylor {
    x0: f64,
    c: [f64; 4],
}

/// Expands `f` about `x0` with exact derivatives up to the third (a third-order dual number,
/// one evaluation). Write `f` with num-dual's `DualNum` methods (`sin`, `exp`, `powi`, …);
/// constants as plain `f64` multiply a dual directly.
///
/// ```
/// use dynsys::linearize::taylor;
/// use num_dual::DualNum;
/// // sin θ about θ0 = 0: the pendulum's sin θ ≈ θ (4-263)
/// let t = taylor(|x| x.sin(), 0.0)?;
/// assert_eq!(t.coefficients(), [0.0, 1.0, 0.0, -1.0 / 6.0]);
/// let x = 0.3_f64;
/// let err = x.sin() - t.linear(x);           // the error of (4-228) ...
/// assert!((err - t.remainder_estimate(x)).abs() < 1e-4); // ... is about -x^3/6
/// # Ok::<(), dynsys::Error>(())
/// ```
///
/// # Errors
/// [`Error::NonFinite`] if `x0`, `f(x0)` or one of the derivatives is not finite (naming
/// which), e.g. `sqrt(x)` at `x0 = 0`.
pub fn taylor<F: Fn(Dual3_64) -> Dual3_64>(f: F, x0: f64) -> Result<Taylor> {
    check_finite("operating value x0", &[x0])?;
    let r = f(Dual3_64::new(x0, 1.0, 0.0, 0.0));
    let c = [r.re, r.v1, r.v2 / 2.0, r.v3 / 6.0];
    for (i, v) in c.iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::NonFinite {
                what: format!("Taylor coefficient c_{i} (4-226) about x0 = {x0}"),
                index: i,
                value: *v,
            });
        }
    }
    Ok(Taylor { x0, c })
}

impl Taylor {
    /// The operating value `x0`.
    pub fn operating_value(&self) -> f64 {
        self.x0
    }
    /// `[c_0, c_1, c_2, c_3]`, `c_i = f⁽ⁱ⁾(x0) / i!` (4-226).
    pub fn coefficients(&self) -> [f64; 4] {
        self.c
    }
    /// The value `c_0 = f(x0)`.
    pub fn value(&self) -> f64 {
        self.c[0]
    }
    /// The slope `c_1 = f'(x0)`.
    pub fn slope(&self) -> f64 {
        self.c[1]
    }
    /// The linearisation (4-228): `c_0 + c_1 (x − x0)`.
    pub fn linear(&self, x: f64) -> f64 {
        self.c[0] + self.c[1] * (x - self.x0)
    }
    /// The truncated series `Σ_{i ≤ order} c_i (x − x0)^i` (4-227); orders above 3 are
    /// truncated to 3.
    pub fn eval(&self, x: f64, order: usize) -> f64 {
        let dx = x - self.x0;
        // Horner on the kept coefficients
        self.c[..=order.min(3)]
            .iter()
            .rev()
            .fold(0.0, |acc, c| acc * dx + c)
    }
    /// The next two terms, `c_2 Δx² + c_3 Δx³`: an estimate of the error `f(x) − linear(x)`
    /// of stopping after the first two terms.
    pub fn remainder_estimate(&self, x: f64) -> f64 {
        let dx = x - self.x0;
        dx * dx * (self.c[2] + self.c[3] * dx)
    }
}

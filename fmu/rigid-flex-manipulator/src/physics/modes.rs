//! Clamped-free Euler–Bernoulli eigenfunctions: the assumed modes of the flexible link.
//!
//! φ_j(x) = cosh βx − cos βx − σ_j (sinh βx − sin βx), with β_j l2 the roots of
//! cos λ cosh λ = −1 and σ_j = (cosh λ + cos λ)/(sinh λ + sin λ). So normalized,
//! ∫₀^l2 φ_j φ_k dx = l2 δ_jk and φ_j(l2) = ±2, so φ is dimensionless and the modal
//! coordinate η_j is a length in metres.

/// The j-th root (j = 1, 2, ...) of cos λ cosh λ + 1 = 0, by Newton's method on
/// cos λ + 1/cosh λ, which stays well scaled for large λ.
pub fn clamped_free_root(j: usize) -> f64 {
    assert!(j >= 1, "modes are numbered from 1");
    let mut lambda = (2 * j - 1) as f64 * std::f64::consts::FRAC_PI_2;
    for _ in 0..50 {
        let f = lambda.cos() + 1.0 / lambda.cosh();
        let df = -lambda.sin() - lambda.sinh() / (lambda.cosh() * lambda.cosh());
        let step = f / df;
        lambda -= step;
        if step.abs() < 1e-15 * lambda {
            break;
        }
    }
    lambda
}

/// One clamped-free mode of a beam of length `length`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Mode {
    /// β_j, 1/m.
    pub beta: f64,
    /// σ_j.
    sigma: f64,
    /// 1 − σ_j, computed without cancellation (σ_j → 1 quickly with j).
    one_minus_sigma: f64,
}

impl Mode {
    pub fn new(j: usize, length: f64) -> Mode {
        let lambda = clamped_free_root(j);
        let denominator = lambda.sinh() + lambda.sin();
        let sigma = (lambda.cosh() + lambda.cos()) / denominator;
        // cosh λ − sinh λ = e^−λ, so 1 − σ = (sin λ − cos λ − e^−λ)/(sinh λ + sin λ).
        let one_minus_sigma = (lambda.sin() - lambda.cos() - (-lambda).exp()) / denominator;
        Mode { beta: lambda / length, sigma, one_minus_sigma }
    }

    /// φ_j(x), dimensionless. cosh u − σ sinh u is written as
    /// ½e^u(1 − σ) + ½e^−u(1 + σ) so high modes keep their digits.
    pub fn shape(&self, x: f64) -> f64 {
        let u = self.beta * x;
        0.5 * u.exp() * self.one_minus_sigma + 0.5 * (-u).exp() * (1.0 + self.sigma) - u.cos() + self.sigma * u.sin()
    }

    /// φ_j''(x), 1/m².
    pub fn curvature(&self, x: f64) -> f64 {
        let u = self.beta * x;
        let b2 = self.beta * self.beta;
        b2 * (0.5 * u.exp() * self.one_minus_sigma + 0.5 * (-u).exp() * (1.0 + self.sigma) + u.cos()
            - self.sigma * u.sin())
    }

    /// ∫₀^l2 φ_j dx = 2σ_j/β_j, m.
    pub fn integral(&self) -> f64 {
        2.0 * self.sigma / self.beta
    }

    /// ∫₀^l2 x φ_j dx = 2/β_j², m².
    pub fn first_moment(&self) -> f64 {
        2.0 / (self.beta * self.beta)
    }
}

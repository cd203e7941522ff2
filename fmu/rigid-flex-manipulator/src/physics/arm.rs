//! The energy-consistent model of `docs/model.md`: Lagrange's equations from
//! T and U, with the beam discretized by `n_modes` clamped-free assumed modes,
//! ω(x,t) = Σ_j φ_j(x) η_j(t).
//!
//! Coordinates q = (θ1, θ2, θ3, η_1..η_n); φ = θ1 + θ2 is the flexible link's
//! absolute elevation. A point of the beam sits at horizontal radius
//! r = l1 cos θ1 + x cos φ − ω sin φ and height z = l1 sin θ1 + x sin φ + ω cos φ.
//! T splits into the vertical-plane part ½ q̇_pᵀ M_p q̇_p over (θ1, θ2, η) and the
//! base rotation ½ I_z θ̇3², and M_ηη = ρ l2 I, which the solver exploits.

use super::modes::Mode;
use super::trig::sin_cos;
use serde::{Deserialize, Serialize};

/// Largest supported beam resolution.
pub const MAX_MODES: usize = 12;

/// Table 1 of the paper plus the model's options. SI units throughout. The values
/// of Table 1 live in one place, the FMU's variable table (`fmu::default_params`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Joint inertias, kg m².
    pub j1: f64,
    pub j2: f64,
    pub j3: f64,
    /// Link lengths, m.
    pub l1: f64,
    pub l2: f64,
    /// Elbow joint mass, kg.
    pub m: f64,
    /// Beam mass per length, kg/m.
    pub rho: f64,
    /// Flexural rigidity, N m².
    pub ei: f64,
    /// Gravity, m/s².
    pub g: f64,
    /// Modal damping ratio.
    pub zeta: f64,
    pub n_modes: usize,
}

/// The model with its modal integrals precomputed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Arm {
    pub params: Params,
    modes: Vec<Mode>,
    /// a_j = ∫φ_j dx, m.
    a: Vec<f64>,
    /// b_j = ∫x φ_j dx, m².
    b: Vec<f64>,
    /// K_j = EI ∫φ_j''² dx = EI β_j⁴ l2, N/m.
    k: Vec<f64>,
    /// Clamped-free natural frequencies ω_j = β_j² √(EI/ρ), rad/s.
    omega: Vec<f64>,
    /// Σa_j², Σa_j b_j, Σb_j²: the modal sums of the Schur complement of M_ηη.
    aa: f64,
    ab: f64,
    bb: f64,
    /// φ_j at the stations l2/10, 2 l2/10, ..., l2; row k holds the n shapes at station k.
    station_shapes: Vec<f64>,
    /// ∫x² dx, ∫x dx over the beam, and 1/M_jj = 1/(ρ l2).
    beam_moments: (f64, f64),
    inv_modal_mass: f64,
}

/// Generalized velocities and positions: the ODE state is (q, q̇).
pub struct Coordinates<'a> {
    pub q: &'a [f64],
    pub qd: &'a [f64],
}

/// Lagrange's equations of the arm at one state, without the elastic and damping
/// forces: the mass matrix M (its entries that vary; M_1j = ρ(lc a_j + b_j), M_2j =
/// ρ b_j, M_jj = ρ l2) and the other generalized forces.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct Forces {
    pub m11: f64,
    pub m12: f64,
    pub m22: f64,
    /// l1 cos θ2, m.
    pub lc: f64,
    /// I_z = M33, kg m².
    pub iz: f64,
    /// On θ1, θ2, θ3: joint torques, Coriolis, centrifugal and gravity forces, N m.
    pub joint: [f64; 3],
    /// On mode j: α_a a_j + α_b b_j + β η_j, N.
    pub alpha_a: f64,
    pub alpha_b: f64,
    pub beta: f64,
}

impl Forces {
    /// self += w · other, field by field (the integrator's predictor extrapolates them).
    pub fn add_scaled(&mut self, w: f64, other: &Forces) {
        self.m11 += w * other.m11;
        self.m12 += w * other.m12;
        self.m22 += w * other.m22;
        self.lc += w * other.lc;
        self.iz += w * other.iz;
        for (joint, other) in self.joint.iter_mut().zip(other.joint) {
            *joint += w * other;
        }
        self.alpha_a += w * other.alpha_a;
        self.alpha_b += w * other.alpha_b;
        self.beta += w * other.beta;
    }
}

/// Sums over the modes that every quantity below needs, with the trigonometry.
struct Kinematics {
    c1: f64,
    s1: f64,
    c2: f64,
    s2: f64,
    cphi: f64,
    sphi: f64,
    /// ∫ω dx, ∫xω dx, ∫ω² dx.
    s0: f64,
    s1x: f64,
    sw2: f64,
    /// d/dt of ∫ω dx and of ∫xω dx, and Σ η_j η̇_j.
    s0_dot: f64,
    s1x_dot: f64,
    eta_eta_dot: f64,
}

impl Arm {
    pub fn new(params: Params) -> Arm {
        let modes: Vec<Mode> = (1..=params.n_modes).map(|j| Mode::new(j, params.l2)).collect();
        let a: Vec<f64> = modes.iter().map(Mode::integral).collect();
        let b: Vec<f64> = modes.iter().map(Mode::first_moment).collect();
        let dot = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(u, v)| u * v).sum::<f64>();
        let (aa, ab, bb) = (dot(&a, &a), dot(&a, &b), dot(&b, &b));
        let l2 = params.l2;
        let station_shapes = (1..=10).flat_map(|k| modes.iter().map(move |m| m.shape(k as f64 / 10.0 * l2))).collect();
        let k = modes.iter().map(|m| params.ei * m.beta.powi(4) * params.l2).collect();
        let omega = modes.iter().map(|m| m.beta * m.beta * (params.ei / params.rho).sqrt()).collect();
        let beam_moments = (l2 * l2 * l2 / 3.0, 0.5 * l2 * l2);
        let inv_modal_mass = 1.0 / (params.rho * l2);
        Arm { params, modes, a, b, k, omega, aa, ab, bb, station_shapes, beam_moments, inv_modal_mass }
    }

    pub fn n(&self) -> usize {
        self.params.n_modes
    }

    /// Number of generalized coordinates, 3 + n_modes.
    pub fn dof(&self) -> usize {
        3 + self.n()
    }

    pub fn modes(&self) -> &[Mode] {
        &self.modes
    }

    pub fn natural_frequencies(&self) -> &[f64] {
        &self.omega
    }

    pub fn stiffness(&self) -> &[f64] {
        &self.k
    }

    /// Each mode's static tip deflection under a unit shoulder acceleration with the
    /// elbow straight, m per rad/s²: |φ_j(l2)| ρ (l1 |a_j| + |b_j|) / K_j. How much of
    /// the tip's response a mode can carry, which falls about as (β_j l2)^-5.
    pub fn static_tip_responses(&self) -> Vec<f64> {
        let p = &self.params;
        (0..self.n())
            .map(|j| {
                let tip = self.modes[j].shape(p.l2).abs();
                tip * p.rho * (p.l1 * self.a[j].abs() + self.b[j].abs()) / self.k[j]
            })
            .collect()
    }

    /// (a_j, b_j) = (∫φ_j dx, ∫x φ_j dx): how the modes couple to the joints.
    pub fn modal_integrals(&self) -> (&[f64], &[f64]) {
        (&self.a, &self.b)
    }

    /// Consistency of a deserialized model: derived data must match its parameters.
    pub fn is_consistent(&self) -> bool {
        self.params.n_modes <= MAX_MODES && *self == Arm::new(self.params.clone())
    }

    #[inline(always)]
    fn kinematics(&self, q: &[f64], qd: &[f64]) -> Kinematics {
        let (s1, c1) = sin_cos(q[0]);
        let (s2, c2) = sin_cos(q[1]);
        let (mut s0, mut s1x, mut sum_eta2) = (0.0, 0.0, 0.0);
        let (mut s0_dot, mut s1x_dot, mut eta_eta_dot) = (0.0, 0.0, 0.0);
        for (((&eta, &eta_dot), a), b) in q[3..].iter().zip(&qd[3..]).zip(&self.a).zip(&self.b) {
            s0 += a * eta;
            s1x += b * eta;
            sum_eta2 += eta * eta;
            s0_dot += a * eta_dot;
            s1x_dot += b * eta_dot;
            eta_eta_dot += eta * eta_dot;
        }
        Kinematics {
            c1,
            s1,
            c2,
            s2,
            cphi: c1 * c2 - s1 * s2,
            sphi: s1 * c2 + c1 * s2,
            s0,
            s1x,
            sw2: self.params.l2 * sum_eta2,
            s0_dot,
            s1x_dot,
            eta_eta_dot,
        }
    }

    /// ∫x² dx and ∫x dx over the beam (tabulated: the division is not free).
    fn beam_moments(&self) -> (f64, f64) {
        self.beam_moments
    }

    /// I_z = J3 + m l1² cos²θ1 + ρ∫r² dx: inertia of everything about the base axis.
    fn base_inertia(&self, k: &Kinematics) -> f64 {
        let p = &self.params;
        let (a, bx) = self.beam_moments();
        let r2 = p.l1 * p.l1 * k.c1 * k.c1 * p.l2
            + k.cphi * k.cphi * a
            + k.sphi * k.sphi * k.sw2
            + 2.0 * p.l1 * k.c1 * k.cphi * bx
            - 2.0 * p.l1 * k.c1 * k.sphi * k.s0
            - 2.0 * k.cphi * k.sphi * k.s1x;
        p.j3 + p.m * p.l1 * p.l1 * k.c1 * k.c1 + p.rho * r2
    }

    /// The vertical-plane mass matrix entries: (M11, M12, M22) and, per mode,
    /// M_1j = ρ(l1 cos θ2 a_j + b_j), M_2j = ρ b_j; M_jj = ρ l2.
    fn planar_mass(&self, k: &Kinematics) -> (f64, f64, f64) {
        let p = &self.params;
        let (a, bx) = self.beam_moments();
        let big_p = a + k.sw2;
        let big_q = p.l1 * (k.c2 * bx - k.s2 * k.s0);
        let m11 = p.j1 + p.j2 + p.m * p.l1 * p.l1 + p.rho * (p.l1 * p.l1 * p.l2 + big_p + 2.0 * big_q);
        let m12 = p.j2 + p.rho * (big_p + big_q);
        let m22 = p.j2 + p.rho * big_p;
        (m11, m12, m22)
    }

    /// The full (3+n)×(3+n) mass matrix M(q), row-major; for tests and analysis.
    pub fn mass_matrix(&self, q: &[f64]) -> Vec<f64> {
        let zeros = vec![0.0; self.dof()];
        let k = self.kinematics(q, &zeros);
        let d = self.dof();
        let mut m = vec![0.0; d * d];
        let (m11, m12, m22) = self.planar_mass(&k);
        m[0] = m11;
        m[1] = m12;
        m[d] = m12;
        m[d + 1] = m22;
        m[2 * d + 2] = self.base_inertia(&k);
        let rho = self.params.rho;
        for j in 0..self.n() {
            let m1j = rho * (self.params.l1 * k.c2 * self.a[j] + self.b[j]);
            let m2j = rho * self.b[j];
            let col = 3 + j;
            m[col] = m1j;
            m[col * d] = m1j;
            m[d + col] = m2j;
            m[col * d + 1] = m2j;
            m[col * d + col] = rho * self.params.l2;
        }
        m
    }

    /// T + U, J.
    pub fn energy(&self, c: &Coordinates) -> f64 {
        self.kinetic_energy(c) + self.potential_energy(c.q)
    }

    pub fn kinetic_energy(&self, c: &Coordinates) -> f64 {
        let m = self.mass_matrix(c.q);
        let d = self.dof();
        let mut t = 0.0;
        for i in 0..d {
            for j in 0..d {
                t += c.qd[i] * m[i * d + j] * c.qd[j];
            }
        }
        0.5 * t
    }

    /// U = ½EI∫ω_xx² dx + g(m l1 sin θ1 + ρ∫z dx), J.
    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        let p = &self.params;
        let zeros = vec![0.0; self.dof()];
        let k = self.kinematics(q, &zeros);
        let (_, bx) = self.beam_moments();
        let elastic: f64 = (0..self.n()).map(|j| 0.5 * self.k[j] * q[3 + j] * q[3 + j]).sum();
        let z_integral = p.l1 * k.s1 * p.l2 + k.sphi * bx + k.cphi * k.s0;
        elastic + p.g * (p.m * p.l1 * k.s1 + p.rho * z_integral)
    }

    /// Power dissipated by the modal damping, η̇ᵀ D η̇, W.
    pub fn damping_power(&self, qd: &[f64]) -> f64 {
        (0..self.n()).map(|j| self.damping(j) * qd[3 + j] * qd[3 + j]).sum()
    }

    /// D_j = 2ζ ω_j ρ∫φ_j² dx.
    pub fn damping(&self, j: usize) -> f64 {
        self.damping_per_omega() * self.omega[j]
    }

    /// D_j / ω_j = 2ζ ρ l2 (∫φ_j² dx = l2 for every mode).
    fn damping_per_omega(&self) -> f64 {
        2.0 * self.params.zeta * self.params.rho * self.params.l2
    }

    /// Everything in Lagrange's equations M q̈ = F(q, q̇, Q) − K̃η − D̃η̇ but the elastic
    /// and damping forces, whose constant stiffness and damping an integrator may want
    /// to treat apart (they make the equations stiff).
    #[inline(always)]
    pub fn forces(&self, c: &Coordinates, torque: [f64; 3]) -> Forces {
        let p = &self.params;
        let (q, qd) = (c.q, c.qd);
        let k = self.kinematics(q, qd);
        let (a_x2, bx) = self.beam_moments();
        let (th1d, th2d, th3d) = (qd[0], qd[1], qd[2]);
        let phid = th1d + th2d;
        let rho = p.rho;

        // Vertical plane: Ṁq̇ − ∂T/∂q, with P = ∫x² + ∫ω², Q = l1(cos θ2 ∫x − sin θ2 ∫ω).
        let p_dot = 2.0 * p.l2 * k.eta_eta_dot;
        let q_theta2 = -p.l1 * (k.s2 * bx + k.c2 * k.s0);
        let q_dot = q_theta2 * th2d - p.l1 * k.s2 * k.s0_dot;
        let bias1 = rho * ((p_dot + 2.0 * q_dot) * th1d + (p_dot + q_dot) * th2d - p.l1 * k.s2 * th2d * k.s0_dot);
        let bias2 = rho * ((p_dot + q_dot) * th1d + p_dot * th2d)
            - (rho * q_theta2 * th1d * phid - rho * p.l1 * k.s2 * th1d * k.s0_dot);

        // Base rotation: ½θ̇3² ∂I_z/∂q enters the plane, İ_z θ̇3 the θ3 equation.
        // ∂r/∂θ1 = −z, ∂r/∂θ2 = −(z − l1 sin θ1), ∂r/∂η_j = −φ_j sin φ.
        let r_integral = p.l1 * k.c1 * p.l2 + k.cphi * bx - k.sphi * k.s0;
        let rz_upper = p.l1 * k.c1 * (k.sphi * bx + k.cphi * k.s0)
            + (a_x2 - k.sw2) * k.sphi * k.cphi
            + k.s1x * (k.cphi * k.cphi - k.sphi * k.sphi);
        let rz = rz_upper + p.l1 * k.s1 * r_integral;
        let iz_theta1 = -2.0 * p.m * p.l1 * p.l1 * k.c1 * k.s1 - 2.0 * rho * rz;
        let iz_theta2 = -2.0 * rho * rz_upper;
        let th3d2_half = 0.5 * th3d * th3d;
        // Σ_j ∂I_z/∂η_j η̇_j with ∂I_z/∂η_j = −2ρ sin φ (l1 cos θ1 a_j + cos φ b_j − sin φ l2 η_j).
        let iz_eta_dot =
            -2.0 * rho * k.sphi * (p.l1 * k.c1 * k.s0_dot + k.cphi * k.s1x_dot - k.sphi * p.l2 * k.eta_eta_dot);
        let iz_dot = iz_theta1 * th1d + iz_theta2 * th2d + iz_eta_dot;

        // Gravity.
        let gz_upper = k.cphi * bx - k.sphi * k.s0;
        let u_theta1 = p.g * (p.m * p.l1 * k.c1 + rho * (p.l1 * k.c1 * p.l2 + gz_upper));
        let u_theta2 = p.g * rho * gz_upper;

        let (m11, m12, m22) = self.planar_mass(&k);
        Forces {
            m11,
            m12,
            m22,
            lc: p.l1 * k.c2,
            iz: self.base_inertia(&k),
            joint: [
                torque[0] - bias1 + th3d2_half * iz_theta1 - u_theta1,
                torque[1] - bias2 + th3d2_half * iz_theta2 - u_theta2,
                torque[2] - iz_dot * th3d,
            ],
            // Centrifugal and Coriolis terms of the plane (ρ l2 φ̇² η_j, −ρ l1 sin θ2 θ̇1² a_j),
            // of the base rotation (½θ̇3² ∂I_z/∂η_j) and gravity.
            alpha_a: -rho * p.l1 * k.s2 * th1d * th1d
                - 2.0 * th3d2_half * rho * k.sphi * p.l1 * k.c1
                - p.g * rho * k.cphi,
            alpha_b: -2.0 * th3d2_half * rho * k.sphi * k.cphi,
            beta: rho * p.l2 * (phid * phid + th3d * th3d * k.sphi * k.sphi),
        }
    }

    /// The elastic and damping force on mode j, −K_j η_j − D_j η̇_j.
    #[inline(always)]
    fn elastic_and_damping(&self, j: usize, eta: f64, eta_dot: f64) -> f64 {
        -self.k[j] * eta - self.damping_per_omega() * self.omega[j] * eta_dot
    }

    /// q̈ from Lagrange's equations M q̈ = Q − Ṁq̇ + ∂T/∂q − ∂U/∂q − Dη̇, where Q are
    /// the joint torques (generalized forces on θ1, θ2, θ3).
    pub fn accelerations(&self, c: &Coordinates, torque: [f64; 3], qdd: &mut [f64]) {
        let f = self.forces(c, torque);
        let (q, qd) = (c.q, c.qd);
        let rho = self.params.rho;
        // M_ηη = ρ l2 I; multiplying by its inverse avoids a division per term.
        let inv_me = self.inv_modal_mass;
        // The modal force without its α terms is kept in qdd until θ̈ is known.
        let (mut a_rest, mut b_rest) = (0.0, 0.0);
        let modal = q[3..].iter().zip(&qd[3..]).zip(self.a.iter().zip(&self.b)).enumerate();
        for ((j, ((&eta, &eta_dot), (a, b))), out) in modal.zip(&mut qdd[3..]) {
            let e = f.beta * eta + self.elastic_and_damping(j, eta, eta_dot);
            *out = e;
            a_rest += a * e;
            b_rest += b * e;
        }
        // Σ a_j f_j and Σ b_j f_j.
        let a_f = f.alpha_a * self.aa + f.alpha_b * self.ab + a_rest;
        let b_f = f.alpha_a * self.ab + f.alpha_b * self.bb + b_rest;

        // The modal rows are eliminated through the diagonal M_ηη (a Schur complement
        // leaves a 2×2 system for θ̈1, θ̈2). With M_1j = ρ(l1 cos θ2 a_j + b_j) and
        // M_2j = ρ b_j its sums over the modes need only Σa², Σab, Σb².
        let lc = f.lc;
        let rho2_me = rho * rho * inv_me;
        let s11 = f.m11 - rho2_me * (lc * lc * self.aa + 2.0 * lc * self.ab + self.bb);
        let s12 = f.m12 - rho2_me * (lc * self.ab + self.bb);
        let s22 = f.m22 - rho2_me * self.bb;
        let rho_me = rho * inv_me;
        let g1 = f.joint[0] - rho_me * (lc * a_f + b_f);
        let g2 = f.joint[1] - rho_me * b_f;
        let inv_det = 1.0 / (s11 * s22 - s12 * s12);
        let th1dd = (g1 * s22 - g2 * s12) * inv_det;
        let th2dd = (s11 * g2 - s12 * g1) * inv_det;
        qdd[0] = th1dd;
        qdd[1] = th2dd;
        qdd[2] = f.joint[2] / f.iz;
        let (alpha_a, alpha_b) = (f.alpha_a - rho * lc * th1dd, f.alpha_b - rho * (th1dd + th2dd));
        for ((out, a), b) in qdd[3..].iter_mut().zip(&self.a).zip(&self.b) {
            *out = (alpha_a * a + alpha_b * b + *out) * inv_me;
        }
    }

    /// The fastest vibration of the arm, rad/s: the largest ω with ω² an eigenvalue
    /// of M⁻¹K over the modal coordinates, the joints free (which raises it above the
    /// clamped-free ω_n). It sets the stable step of an explicit integrator. Found by
    /// power iteration on the model's own accelerations at rest, without gravity, over
    /// elbow angles across the range (the mass matrix varies with cos θ2 only).
    pub fn fastest_vibration(&self) -> f64 {
        let mut unloaded = self.clone();
        unloaded.params.g = 0.0;
        unloaded.params.zeta = 0.0;
        let (n, dof) = (self.n(), self.dof());
        let qd = vec![0.0; dof];
        let mut qdd = vec![0.0; dof];
        let mut fastest: f64 = 0.0;
        for elbow in [0.0, 0.25, 0.5, 0.75, 1.0] {
            let mut q = vec![0.0; dof];
            q[1] = elbow * std::f64::consts::PI;
            // Start along every mode so that none is missed.
            q[3..].fill(1.0);
            let mut eigenvalue = 0.0;
            for _ in 0..200 {
                // The map is linear in η up to O(|η|²) terms of M, negligible at this scale.
                let norm = q[3..].iter().map(|v| v * v).sum::<f64>().sqrt();
                q[3..].iter_mut().for_each(|v| *v *= 1e-9 / norm);
                unloaded.accelerations(&Coordinates { q: &q, qd: &qd }, [0.0; 3], &mut qdd);
                let next: f64 = qdd[3..].iter().map(|v| v * v).sum::<f64>().sqrt() / 1e-9;
                for j in 0..n {
                    q[3 + j] = -qdd[3 + j];
                }
                let settled = (next - eigenvalue).abs() <= 1e-12 * next;
                eigenvalue = next;
                if settled {
                    break;
                }
            }
            fastest = fastest.max(eigenvalue.sqrt());
        }
        fastest
    }

    /// ω at the station (k+1)/10 · l2, k = 0..9, from shapes tabulated at construction.
    pub fn deflection_at_station(&self, q: &[f64], k: usize) -> f64 {
        let shapes = &self.station_shapes[k * self.n()..(k + 1) * self.n()];
        shapes.iter().zip(&q[3..]).map(|(phi, eta)| phi * eta).sum()
    }

    /// ω(x) for the given modal coordinates, m.
    pub fn deflection(&self, q: &[f64], x: f64) -> f64 {
        self.modes.iter().enumerate().map(|(j, mode)| mode.shape(x) * q[3 + j]).sum()
    }

    /// Position of the beam's point at `x` along the flexible link, deflected by `w`, in
    /// the fixed frame (origin at the shoulder, Z the base axis), m; x = 0 is the elbow.
    pub fn beam_point(&self, q: &[f64], x: f64, w: f64) -> [f64; 3] {
        let p = &self.params;
        let phi = q[0] + q[1];
        let r = p.l1 * q[0].cos() + x * phi.cos() - w * phi.sin();
        let z = p.l1 * q[0].sin() + x * phi.sin() + w * phi.cos();
        [r * q[2].cos(), r * q[2].sin(), z]
    }

    /// Position of station k = 0..9 (at (k+1)/10 · l2, the stations of
    /// `deflection_at_station`) in the fixed frame, m.
    pub fn station_position(&self, q: &[f64], k: usize) -> [f64; 3] {
        self.beam_point(q, (k + 1) as f64 / 10.0 * self.params.l2, self.deflection_at_station(q, k))
    }
}

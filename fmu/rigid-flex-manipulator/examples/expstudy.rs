// Prototype: exponential (trigonometric) collocation at the Gauss nodes, dense Newton.
use nalgebra::{DMatrix, DVector};
use rigid_flex_manipulator::fmu::default_params;
use rigid_flex_manipulator::physics::arm::{Arm, Coordinates, Params};
use rigid_flex_manipulator::physics::plant::{Integrator, Simulation};

const R: f64 = 0.288_675_134_594_812_9;
const C: [f64; 2] = [0.5 - R, 0.5 + R];
const A: [[f64; 2]; 2] = [[0.25, 0.25 - R], [0.25 + R, 0.25]];
const A_BAR: [[f64; 2]; 2] = [[1.0 / 24.0, 0.125 - 0.5 * R], [0.125 + 0.5 * R, 1.0 / 24.0]];
const B: [f64; 2] = [0.5, 0.5];
const B_BAR: [f64; 2] = [0.25 + 0.5 * R, 0.25 - 0.5 * R];

struct Exp { arm: Arm, m: f64, w: Vec<f64>, k: Vec<f64>, evals: u64 }
// [pos, vel] weights of ∫_0^tau e^{(tau-s)L} e2 l_k(s) ds for k = 0, 1; and e^{tau L}
fn weights(om: f64, tau: f64, h: f64) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
    let z = om * tau;
    let (s, c) = z.sin_cos();
    let f0 = [(1.0 - c) / (om * om), s / om];
    let f1 = [tau * f0[0] - (s - z * c) / om.powi(3), tau * f0[1] - (c - 1.0 + z * s) / (om * om)];
    let (t0, t1) = (C[0] * h, C[1] * h);
    let d = t1 - t0;
    let w0 = [(t1 * f0[0] - f1[0]) / d, (t1 * f0[1] - f1[1]) / d];
    let w1 = [(f1[0] - t0 * f0[0]) / d, (f1[1] - t0 * f0[1]) / d];
    let e = [[c, s / om], [-om * s, c]];
    ([w0, w1], e)
}
impl Exp {
    fn new(p: Params) -> Exp { let arm = Arm::new(p.clone()); let m = p.rho * p.l2; let w = arm.natural_frequencies().to_vec(); let k = arm.stiffness().to_vec(); Exp { arm, m, w, k, evals: 0 } }
    // stage states from unknowns u = [Xθ_0 (3), g_0 (n), Xθ_1, g_1]
    fn stages(&self, q: &[f64], qd: &[f64], u: &[f64], h: f64) -> [(Vec<f64>, Vec<f64>, Vec<f64>); 2] {
        let n = self.arm.n(); let d = 3 + n;
        [0, 1].map(|i| {
            let mut sq = vec![0.0; d]; let mut sv = vec![0.0; d]; let mut x = vec![0.0; d];
            for a in 0..3 {
                sq[a] = q[a] + C[i] * h * qd[a] + h * h * (A_BAR[i][0] * u[a] + A_BAR[i][1] * u[d + a]);
                sv[a] = qd[a] + h * (A[i][0] * u[a] + A[i][1] * u[d + a]);
                x[a] = u[i * d + a];
            }
            for j in 0..n {
                let (w, e) = weights(self.w[j], C[i] * h, h);
                let (g0, g1) = (u[3 + j], u[d + 3 + j]);
                sq[3 + j] = e[0][0] * q[3 + j] + e[0][1] * qd[3 + j] + (w[0][0] * g0 + w[1][0] * g1) / self.m;
                sv[3 + j] = e[1][0] * q[3 + j] + e[1][1] * qd[3 + j] + (w[0][1] * g0 + w[1][1] * g1) / self.m;
                x[3 + j] = (u[i * d + 3 + j] - self.k[j] * sq[3 + j]) / self.m;
            }
            (sq, sv, x)
        })
    }
    fn residual(&mut self, q: &[f64], qd: &[f64], u: &[f64], h: f64, tau: [f64; 3]) -> DVector<f64> {
        let d = 3 + self.arm.n();
        let st = self.stages(q, qd, u, h);
        let mut r = DVector::zeros(2 * d);
        for i in 0..2 {
            let mut acc = vec![0.0; d];
            self.arm.accelerations(&Coordinates { q: &st[i].0, qd: &st[i].1 }, tau, &mut acc);
            self.evals += 1;
            for a in 0..d { r[i * d + a] = acc[a] - st[i].2[a]; }
        }
        r
    }
    fn step(&mut self, q: &mut [f64], qd: &mut [f64], h: f64, tau: [f64; 3]) {
        let n = self.arm.n(); let d = 3 + n;
        let mut acc = vec![0.0; d];
        self.arm.accelerations(&Coordinates { q, qd }, tau, &mut acc);
        let mut u = vec![0.0; 2 * d];
        for i in 0..2 { for a in 0..3 { u[i * d + a] = acc[a]; } for j in 0..n { u[i * d + 3 + j] = self.m * acc[3 + j] + self.k[j] * q[3 + j]; } }
        for _ in 0..20 {
            let r = self.residual(q, qd, &u, h, tau);
            let mut jac = DMatrix::zeros(2 * d, 2 * d);
            for c in 0..2 * d {
                let eps = 1e-7 * (1.0 + u[c].abs());
                let mut up = u.clone(); up[c] += eps;
                let rp = self.residual(q, qd, &up, h, tau);
                for a in 0..2 * d { jac[(a, c)] = (rp[a] - r[a]) / eps; }
            }
            let du = jac.lu().solve(&(-&r)).unwrap();
            let mut big: f64 = 0.0;
            for c in 0..2 * d { u[c] += du[c]; big = big.max(du[c].abs() / (1.0 + u[c].abs())); }
            if big < 1e-14 { break; }
        }
        for a in 0..3 {
            q[a] += h * (qd[a] + h * (B_BAR[0] * u[a] + B_BAR[1] * u[d + a]));
            qd[a] += h * (B[0] * u[a] + B[1] * u[d + a]);
        }
        for j in 0..n {
            let (w, e) = weights(self.w[j], h, h);
            let (g0, g1) = (u[3 + j], u[d + 3 + j]);
            let (eta, etad) = (q[3 + j], qd[3 + j]);
            q[3 + j] = e[0][0] * eta + e[0][1] * etad + (w[0][0] * g0 + w[1][0] * g1) / self.m;
            qd[3 + j] = e[1][0] * eta + e[1][1] * etad + (w[0][1] * g0 + w[1][1] * g1) / self.m;
        }
    }
}
fn table() -> Vec<[f64; 3]> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/torque_table.csv")).unwrap();
    text.lines().filter(|l| !l.starts_with('#') && !l.starts_with("time")).map(|l| { let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect(); [v[1], v[2], v[3]] }).collect()
}
fn disturbance(t: f64) -> [f64; 3] { use std::f64::consts::PI; [0.072 * (PI * t).sin() + (5.0 * PI * t).cos(), 0.16 * (PI * t).sin() + (2.0 * PI * t).cos(), 0.084 * (PI * t).sin() + (4.0 * PI * t).cos()] }
fn main() {
    if std::env::args().nth(1).as_deref() == Some("modal") { for n in [1usize, 4, 8] { for k in [0, n - 1] { for h in [1e-5, 1e-4, 1e-3, 1e-2, 0.05] { println!("n {n} mode {} h {h:e}: {:.2e}/s", k + 1, modal(n, k, h)); } } } return; }
    let tab = table();
    let n: usize = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(4);
    let h: f64 = std::env::args().nth(2).map(|s| s.parse().unwrap()).unwrap_or(1e-3);
    let sub: usize = std::env::args().nth(3).map(|s| s.parse().unwrap()).unwrap_or(1);
    let p = Params { n_modes: n, ..default_params() };
    let steps = (5.0 / h).round() as usize;
    let force = |i: usize| { let t = i as f64 * h; let row = ((t + 1e-9) / 1e-3).floor() as usize; let d = disturbance(t); [0, 1, 2].map(|k| tab[row][k].clamp(-6.0, 6.0) + d[k]) };
    let mut reference = Simulation::with_integrator(p.clone(), [0.0; 3], 1e-5, Integrator::Rk4);
    let mut ex = Exp::new(p.clone());
    let d = 3 + n;
    let (mut q, mut qd) = (vec![0.0; d], vec![0.0; d]);
    let (mut ew, mut et) = (0.0f64, 0.0f64);
    for i in 0..steps {
        let f = force(i);
        reference.advance(f, h).unwrap();
        for _ in 0..sub { ex.step(&mut q, &mut qd, h / sub as f64, f); }
        let rq = reference.q();
        ew = ew.max((ex.arm.deflection_at_station(&q, 9) - reference.arm.deflection_at_station(rq, 9)).abs());
        for a in 0..3 { et = et.max((q[a] - rq[a]).abs()); }
    }
    println!("exp-collocation n {n} h {h:e} sub {sub}: w err {ew:.2e} th err {et:.2e}");
    // energy: pulse 0.2 s then 10 s free, g = 0, zeta = 0
    let mut ex = Exp::new(p.clone());
    let (mut q, mut qd) = (vec![0.0; d], vec![0.0; d]);
    for _ in 0..(0.2 / h).round() as usize { for _ in 0..sub { ex.step(&mut q, &mut qd, h / sub as f64, [1.0, -0.8, 0.6]); } }
    let e0 = ex.arm.energy(&Coordinates { q: &q, qd: &qd });
    let mut drift = 0.0f64;
    for _ in 0..(10.0 / h).round() as usize { for _ in 0..sub { ex.step(&mut q, &mut qd, h / sub as f64, [0.0; 3]); } drift = drift.max((ex.arm.energy(&Coordinates { q: &q, qd: &qd }) - e0).abs() / e0); }
    println!("  energy drift over 10 s {drift:.2e}");
}
#[allow(dead_code)]
pub fn modal(n: usize, k: usize, h: f64) -> f64 {
    use nalgebra::SymmetricEigen;
    let p = Params { n_modes: n, ..default_params() };
    let mut ex = Exp::new(p);
    let d = 3 + n;
    let q0 = vec![0.0; d];
    let mass = DMatrix::from_row_slice(d, d, &ex.arm.mass_matrix(&q0));
    let stiff = DMatrix::from_fn(d, d, |i, j| if i == j && i >= 3 { ex.arm.stiffness()[i - 3] } else { 0.0 });
    let l = mass.clone().cholesky().unwrap().l();
    let li = l.try_inverse().unwrap();
    let eig = SymmetricEigen::new(&li * stiff * li.transpose());
    let mut modes: Vec<(f64, DVector<f64>)> = (0..d).filter(|&k| eig.eigenvalues[k] > 1e-6).map(|k| (eig.eigenvalues[k].sqrt(), li.transpose() * eig.eigenvectors.column(k))).collect();
    modes.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (om, sh) = (&modes[k].0, &modes[k].1);
    let amp = 1e-6 / sh.rows(3, n).amax();
    let mut q: Vec<f64> = sh.iter().map(|s| amp * s).collect();
    let mut qd = vec![0.0; d];
    let energy = |q: &[f64], qd: &[f64]| { let w = &mass * sh; let xi = w.dot(&DVector::from_column_slice(q)); let xd = w.dot(&DVector::from_column_slice(qd)); 0.5 * xd * xd + 0.5 * om * om * xi * xi };
    let e0 = energy(&q, &qd);
    let dur = if h < 1e-4 { 5000.0 * h } else { 1.0 };
    let mut worst = 0.0f64;
    for _ in 0..(dur / h).round() as usize { ex.step(&mut q, &mut qd, h, [0.0; 3]); worst = worst.max((energy(&q, &qd) - e0).abs() / e0); }
    worst / dur
}

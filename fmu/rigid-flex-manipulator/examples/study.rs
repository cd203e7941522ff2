use rigid_flex_manipulator::fmu::default_params;
use rigid_flex_manipulator::physics::arm::Params;
use rigid_flex_manipulator::physics::plant::{Integrator, Plan, Simulation};
use std::time::Instant;

fn table() -> Vec<[f64; 3]> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/torque_table.csv")).unwrap();
    text.lines().filter(|l| !l.starts_with('#') && !l.starts_with("time")).map(|l| {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        [v[1], v[2], v[3]]
    }).collect()
}
fn disturbance(t: f64) -> [f64; 3] {
    use std::f64::consts::PI;
    [0.24 * 0.3 * (PI * t).sin() + (5.0 * PI * t).cos(), 0.32 * 0.5 * (PI * t).sin() + (2.0 * PI * t).cos(), 0.28 * 0.3 * (PI * t).sin() + (4.0 * PI * t).cos()]
}
fn run(integ: Integrator, n: usize, max_step: f64, h: f64, tab: &[[f64; 3]], plan: Option<Plan>) -> (Vec<[f64; 4]>, f64, u64) {
    let mut sim = Simulation::with_integrator(Params { n_modes: n, ..default_params() }, [0.0; 3], max_step, integ);
    let steps = (5.0 / h).round() as usize;
    let start = Instant::now();
    let mut out = Vec::with_capacity(steps);
    for i in 0..steps {
        let t = i as f64 * h;
        let row = ((t + 1e-9) / 1e-3).floor() as usize;
        let d = disturbance(t);
        let f = [0, 1, 2].map(|k| tab[row][k].clamp(-6.0, 6.0) + d[k]);
        match plan { Some(p) => sim.advance_as(f, h, p).unwrap(), None => sim.advance(f, h).unwrap() }
        let q = sim.q();
        out.push([q[0], q[1], q[2], sim.arm.deflection_at_station(q, 9)]);
    }
    (out, start.elapsed().as_secs_f64(), sim.evaluations())
}
fn err(a: &[[f64; 4]], b: &[[f64; 4]]) -> (f64, f64) {
    let mut w: f64 = 0.0; let mut th: f64 = 0.0;
    for (x, y) in a.iter().zip(b) { w = w.max((x[3] - y[3]).abs()); for k in 0..3 { th = th.max((x[k] - y[k]).abs()); } }
    (w, th)
}
fn main() {
    let tab = table();
    let args: Vec<String> = std::env::args().collect();
    let ns: Vec<usize> = args.get(1).map(|s| s.split(',').map(|x| x.parse().unwrap()).collect()).unwrap_or(vec![1, 4, 8, 12]);
    for h in [1e-3, 2.5e-4] {
        for &n in &ns {
            let (reference, _, _) = run(Integrator::Rk4, n, 1e-5, h, &tab, None);
            let (r, _, ev) = run(Integrator::Rk4, n, 0.0, h, &tab, None);
            let (w, th) = err(&r, &reference);
            println!("h {h:e} n {n}: rk4 default w {w:.2e} th {th:.2e} evals/step {:.2}", ev as f64 / r.len() as f64);
            let (r, _, ev) = run(Integrator::Gauss, n, 0.0, h, &tab, None);
            let (w, th) = err(&r, &reference);
            let plan = Simulation::new(Params { n_modes: n, ..default_params() }, [0.0; 3], 0.0).plan(h).unwrap();
            println!("  gauss automatic {plan:?}: w {w:.2e} th {th:.2e} evals/step {:.2}", ev as f64 / r.len() as f64);
            if std::env::var("ALL").is_err() { continue; }
            for stages in 2..=4 {
                let mut line = format!("  s {stages}:");
                for steps in [1u64, 2, 3, 4, 6, 8] {
                    let (r, _, ev) = run(Integrator::Gauss, n, 0.0, h, &tab, Some(Plan { steps, stages }));
                    let (w, th) = err(&r, &reference);
                    line += &format!(" K{steps} {w:.1e}/{th:.1e}/{:.1}", ev as f64 / r.len() as f64);
                }
                println!("{line}");
            }
        }
    }
}

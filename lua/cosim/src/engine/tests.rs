//! The engine against mock units: ordering, Jacobi delay, loops, observers and
//! manipulators, with no FMU built.

use super::algorithm::{evaluation_order, Point, StepSize};
use super::manipulator::{Changes, Manipulator};
use super::mock::{Mock, Var};
use super::observer::Observer;
use super::signal::Signal;
use super::unit::{Unit, VarRef};
use super::System;
use fmi_import::Result;
use std::cell::RefCell;
use std::rc::Rc;

const H: f64 = 0.1;

/// y is the time its state has reached; it depends on no input.
fn clock(name: &str) -> Mock {
    Mock::new(name, &[Var::Output("y", &[])], |v, step| {
        if let Some((t, h)) = step {
            v[0] = t + h;
        }
    })
}

/// y = 2 u, directly.
fn gain(name: &str) -> Mock {
    Mock::new(name, &[Var::Input("u", 0.0), Var::Output("y", &["u"])], |v, _| v[1] = 2.0 * v[0])
}

/// y = u + 10 v, directly.
fn pair(name: &str) -> Mock {
    Mock::new(name, &[Var::Input("u", 7.0), Var::Input("v", 0.0), Var::Output("y", &["u", "v"])], |v, _| {
        v[2] = v[0] + 10.0 * v[1]
    })
}

fn system(units: Vec<Mock>) -> System {
    let mut s = System::new(0.0, 1.0, StepSize::Fixed(H)).unwrap();
    for u in units {
        s.add_unit(Box::new(u)).unwrap();
    }
    s
}

/// A chain clock -> g1 -> g2 with both gains feeding through, added in reverse.
fn chain(jacobi: bool) -> System {
    let mut s = system(vec![gain("g2"), gain("g1"), clock("clock")]);
    s.jacobi = jacobi;
    s.connect("clock.y", "g1.u").unwrap();
    s.connect("g1.y", "g2.u").unwrap();
    s.record("g2.y").unwrap();
    s
}

#[test]
fn feedthrough_orders_sources_first_and_values_arrive_at_the_same_instant() {
    let mut s = chain(false);
    // g1 (unit 1) before g2 (unit 0); the clock's output depends on no input, so it
    // may come anywhere.
    let order = evaluation_order(&s.units, &s.connections, false).unwrap();
    let position = |unit| order.iter().position(|&u| u == unit).unwrap();
    assert!(position(1) < position(0), "{order:?}");
    let trial = s.run_trial().unwrap();
    assert_eq!(trial.time.len(), 11);
    for (t, y) in trial.time.iter().zip(trial.column("g2.y").unwrap()) {
        assert_eq!(*y, 4.0 * t, "at t = {t}");
    }
}

#[test]
fn jacobi_delays_each_feedthrough_path_by_one_step() {
    let trial = chain(true).run_trial().unwrap();
    let y = trial.column("g2.y").unwrap();
    assert_eq!(y[0], 0.0);
    for k in 1..trial.time.len() {
        // g1's output at t_k still comes from the input it got at t_(k-1).
        assert_eq!(y[k], 4.0 * trial.time[k - 1], "at t = {}", trial.time[k]);
    }
}

#[test]
fn an_algebraic_loop_is_an_error_naming_its_connections_and_jacobi_runs_it() {
    let mut s = system(vec![gain("a"), gain("b"), clock("c")]);
    s.connect("a.y", "b.u").unwrap();
    s.connect("b.y", "a.u").unwrap();
    let e = s.run_trial().unwrap_err().to_string();
    assert!(e.contains("algebraic loop") && e.contains("a.y -> b.u") && e.contains("b.y -> a.u"), "{e}");
    assert!(!e.contains("c."), "the loop names only its own connections: {e}");
    s.jacobi = true;
    s.run_trial().unwrap();
}

/// Every event an observer hears, in order.
#[derive(Default)]
struct Events(Rc<RefCell<Vec<String>>>);

impl Observer for Events {
    fn trial_started(&mut self, _: &mut [Box<dyn Unit>], at: Point) -> Result<()> {
        self.0.borrow_mut().push(format!("start {} {}", at.steps_taken, at.time));
        Ok(())
    }
    fn observe(&mut self, _: &mut [Box<dyn Unit>], at: Point, last: bool) -> Result<()> {
        self.0.borrow_mut().push(format!("point {} {}{}", at.steps_taken, at.time, if last { " last" } else { "" }));
        Ok(())
    }
    fn restored(&mut self, at: Point) {
        self.0.borrow_mut().push(format!("restored {} {}", at.steps_taken, at.time));
    }
    fn trial_ended(&mut self) {
        self.0.borrow_mut().push("end".into());
    }
}

#[test]
fn an_observer_hears_every_point_while_the_recorder_decimates() {
    let mut s = system(vec![clock("clock")]);
    s.record("clock.y").unwrap();
    s.recorder.decimation = 3;
    let events = Rc::new(RefCell::new(Vec::new()));
    s.observers.push(Box::new(Events(Rc::clone(&events))));
    let trial = s.run_trial().unwrap();
    let mut expected = vec!["start 0 0".to_string()];
    for k in 1..=10 {
        let t = if k == 10 { 1.0 } else { k as f64 * H };
        expected.push(format!("point {k} {t}{}", if k == 10 { " last" } else { "" }));
    }
    expected.push("end".into());
    assert_eq!(*events.borrow(), expected);
    assert_eq!(trial.time, vec![0.0, 3.0 * H, 6.0 * H, 9.0 * H, 1.0], "every 3rd point and stop");
    assert_eq!(trial.column("clock.y").unwrap(), trial.time.as_slice());
}

#[test]
fn a_restored_state_rewinds_the_units_the_point_and_the_rows() {
    let mut s = system(vec![clock("clock")]);
    s.record("clock.y").unwrap();
    let events = Rc::new(RefCell::new(Vec::new()));
    s.observers.push(Box::new(Events(Rc::clone(&events))));
    s.initialize().unwrap();
    s.step_until(0.5).unwrap();
    let saved = s.save_state().unwrap();
    s.step_until(0.8).unwrap();
    s.restore_state(saved).unwrap();
    assert_eq!(s.time(), Some(0.5));
    assert!(events.borrow().contains(&"restored 5 0.5".to_string()));
    s.step_until(1.0).unwrap();
    let trial = s.finish().unwrap();
    assert_eq!(trial.time.len(), 11, "rows after the saved point were dropped, then recorded again");
    assert_eq!(trial.column("clock.y").unwrap(), trial.time.as_slice());
}

/// Sets its target to 1 from t = 0.5 on, and leaves it alone before.
struct Switch {
    targets: Vec<VarRef>,
}

impl Manipulator for Switch {
    fn targets(&self) -> &[VarRef] {
        &self.targets
    }
    fn apply(&mut self, t: f64, changes: &mut Changes) -> Result<()> {
        if t >= 0.5 {
            changes.set(0, 1.0);
        }
        Ok(())
    }
}

#[test]
fn a_manipulator_changes_its_input_from_its_point_on_and_leaves_it_alone_before() {
    let mut s = system(vec![pair("p")]);
    s.input("p.v", Signal::Constant(3.0)).unwrap();
    let target = s.resolve("p.u").unwrap();
    s.manipulators.push(Box::new(Switch { targets: vec![target] }));
    s.record("p.y").unwrap();
    let trial = s.run_trial().unwrap();
    for (t, y) in trial.time.iter().zip(trial.column("p.y").unwrap()) {
        // Before 0.5 u keeps its start value 7; the external v = 3 is set throughout.
        let expected = if *t >= 0.5 { 1.0 + 30.0 } else { 7.0 + 30.0 };
        assert_eq!(*y, expected, "at t = {t}");
    }
}

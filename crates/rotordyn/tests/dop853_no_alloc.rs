//! The integration loop must not allocate once the integrator is constructed.
//! (Separate test binary because it installs a counting global allocator.)

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use rotordyn::numerics::integrate::{Control, Dop853, Dop853Options, OdeSystem};

struct CountingAlloc;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; only counts calls on the current thread.
unsafe impl GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

struct Duffing;

impl OdeSystem for Duffing {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = y[1];
        dydt[1] = -y[0] - y[0].powi(3) - 0.1 * y[1] + (1.3 * t).cos();
    }
}

#[test]
fn integrate_does_not_allocate() {
    let mut solver = Dop853::new(2, Dop853Options::default());
    let mut sys = Duffing;
    let mut y = [1.0, 0.0];
    let mut out = [0.0; 2];
    let mut sum = 0.0;

    let before = allocations();
    let stats = solver
        .integrate(&mut sys, 0.0, &mut y, 50.0, |step| {
            step.eval(0.5 * (step.t_old() + step.t()), &mut out);
            sum += out[0];
            Control::Continue
        })
        .unwrap();
    let after = allocations();

    assert!(stats.n_accepted > 50 && sum.is_finite());
    assert_eq!(after - before, 0, "allocations during integrate");
}

/// The shared first-order form allocates nothing in its right-hand side: the rotor's
/// fixed-size fast path (time marching) and the generic form with its variational part
/// (shooting, Floquet by monodromy).
#[test]
fn first_order_forms_do_not_allocate() {
    use rotordyn::model::drive::DrivenRotor;
    use rotordyn::model::system::{RotorBearingSystem, SystemSpec};
    use rotordyn::numerics::integrate::second_order::{FixedFirstOrderForm, Summation};
    use rotordyn::numerics::integrate::FirstOrderForm;

    let system = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
    let mut fixed = FixedFirstOrderForm::<DrivenRotor, 5>::new(DrivenRotor::configured(&system));
    let mut generic =
        FirstOrderForm::with_summation(DrivenRotor::configured(&system), Summation::Premultiplied);
    generic.set_variational(true);
    let mut y = vec![0.0; 110];
    y[..10].copy_from_slice(&[1e-6, -2e-6, 3e-6, 1e-6, 2e-6, 0.0, 1e-3, 0.0, -1e-3, 0.0]);
    for i in 0..10 {
        y[10 + 11 * i] = 1.0;
    }
    let mut dy = vec![0.0; 110];
    let before = allocations();
    for k in 0..100 {
        let t = 1e-4 * k as f64;
        fixed.rhs(t, &y[..10], &mut dy[..10]);
        generic.rhs(t, &y, &mut dy);
    }
    let after = allocations();
    assert!(dy.iter().all(|v| v.is_finite()));
    assert_eq!(
        after - before,
        0,
        "allocations in the first-order forms' rhs"
    );
}

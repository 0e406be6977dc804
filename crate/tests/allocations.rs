//! No heap allocation per Gauss–Newton iteration: a counting global allocator shows that a
//! fusion needing many iterations allocates exactly as often as one needing few.

mod sim;
use nalgebra::Vector3;
use shieldpose::fusion::{self, Prior};
use shieldpose::inclinometer::Model;
use shieldpose::rotation::Attitude;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts the allocations of the current thread only (the test harness allocates on others).
struct Counting;
thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCS.with(|c| c.get())
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn allocations_do_not_depend_on_the_iteration_count() {
    let s = sim::scene(
        7.0,
        &sim::three_prisms(),
        Vector3::new(10.0, 20.0, 0.0),
        (0.3, 0.002),
        (0.01, -0.01, 0.005),
        Attitude {
            yaw: 2.0,
            pitch: 0.08,
            roll: -0.07,
        },
        Vector3::new(500.0, 800.0, -3.0),
        Model::Rigorous,
    );
    let obs = s.observations(0.001);
    let (b, a) = (
        (s.readings_deg[0]).to_radians(),
        (s.readings_deg[1]).to_radians(),
    );
    let (beta, sin_alpha) = shieldpose::inclinometer::readings_to_tilt(b, a).unwrap();
    let d1 = sim::d0(0.0005);
    let run = |prior: Option<&Prior>| {
        let before = allocations();
        let f = fusion::solve(&s.setup.frame, &s.setup.mounting, &obs, prior).unwrap();
        (allocations() - before, f.iterations)
    };
    // With the exact prior Gauss–Newton starts at the solution; a weak prior 0.05 rad off makes
    // it start far away and iterate more.
    let exact = Prior {
        beta_ts: beta,
        sin_alpha_ts: sin_alpha,
        d1,
    };
    let far = Prior {
        beta_ts: beta + 0.05,
        sin_alpha_ts: sin_alpha - 0.05,
        d1: d1 * 1e8,
    };
    run(Some(&exact)); // warm-up: one-time lazy initialisation is not per iteration
    let (n_few, it_few) = run(Some(&exact));
    let (n_many, it_many) = run(Some(&far));
    assert!(it_many >= it_few + 2, "iterations {it_few} vs {it_many}");
    assert_eq!(
        n_few, n_many,
        "allocations {n_few} ({it_few} iterations) vs {n_many} ({it_many} iterations)"
    );
}

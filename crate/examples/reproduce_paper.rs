//! Reproduces the paper's case study (Pan & Fan 2018, §4): Tables 4 and 5 beside ours (both
//! models, P1P2 and P1P2P3), the Fig. 5 ranges, Table 1's experiment over many seeds, and the
//! Monte-Carlo check of the robust covariance. Run with
//! `cargo run --release --example reproduce_paper`; `docs/validation.md` holds its output.

#[path = "support/paper_cases.rs"]
mod paper_cases;
use paper_cases::*;
use shieldpose::inclinometer::Model;

fn main() {
    let rows = [
        (0, 2, "group 1 + P1P2"),
        (1, 2, "group 2 + P1P2"),
        (0, 3, "group 1 + P1P2P3"),
        (1, 3, "group 2 + P1P2P3"),
    ];
    for (model, table, name) in [
        (
            Model::AxesParallel,
            &TABLE4,
            "Table 4 (model 1, axes parallel)",
        ),
        (Model::Rigorous, &TABLE5, "Table 5 (model 2, rigorous)"),
    ] {
        println!("## {name}: truth − computed, mm (the paper's sign)\n");
        println!("| case | | tail ΔX | tail ΔY | tail ΔZ | head ΔX | head ΔY | head ΔZ |");
        println!("|---|---|---:|---:|---:|---:|---:|---:|");
        let mut worst: f64 = 0.0;
        for (k, (group, n, label)) in rows.iter().enumerate() {
            let ours = table45_row(model, *group, *n);
            let fmt = |v: &[f64; 6]| {
                v.iter()
                    .map(|x| format!("{x:.2}"))
                    .collect::<Vec<_>>()
                    .join(" | ")
            };
            println!("| {label} | paper | {} |", fmt(&table[k]));
            println!("| | ours | {} |", fmt(&ours));
            if model == Model::AxesParallel {
                worst = worst.max(
                    ours.iter()
                        .zip(&table[k])
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max),
                );
            } else {
                worst = worst.max(ours.iter().map(|a| a.abs()).fold(0.0, f64::max));
            }
        }
        match model {
            Model::AxesParallel => println!("\nLargest difference from the printed Table 4: {worst:.2} mm.\n"),
            Model::Rigorous => println!(
                "\nLargest |truth − computed| with model 2: {worst:.4} mm (only the 1e-4° rounding of the printed \
                 readings); Table 5's sub-mm values come from the paper's own simulated data.\n"
            ),
        }
    }
    println!("## Fig. 5: model 2 − model 1 (eq. 7), beta = 1°, readings over ±2° by 0.05°\n");
    println!("| delta | Δpitch min | Δpitch max | Δroll min | Δroll max |");
    println!("|---:|---:|---:|---:|---:|");
    for d in [0.3, 0.9] {
        let ((b0, b1), (a0, a1)) = fig5_ranges(d);
        println!("| {d}° | {b0:.4}° | {b1:.4}° | {a0:.4}° | {a1:.4}° |");
    }
    let seeds = 500;
    let draws: Vec<[f64; 2]> = (0..seeds).map(table1_draw).collect();
    let stat = |k: usize| {
        let m = draws.iter().map(|d| d[k]).sum::<f64>() / seeds as f64;
        let s =
            (draws.iter().map(|d| (d[k] - m).powi(2)).sum::<f64>() / (seeds as f64 - 1.0)).sqrt();
        (m, s)
    };
    let ((mp, sp), (ms, ss)) = (stat(0), stat(1));
    println!("\n## Table 1: robust estimate − truth with +3σ 'gross' errors, {seeds} seeds (paper's mean start)\n");
    println!("| | pitch | roll |\n|---|---:|---:|");
    println!("| paper (one draw) | −0.00001° | +0.00012° |");
    println!("| ours, mean ± sd | {mp:+.5}° ± {sp:.5}° | {ms:+.5}° ± {ss:.5}° |");
    println!(
        "| ours, seed 0 | {:+.5}° | {:+.5}° |",
        draws[0][0], draws[0][1]
    );
    println!("\n## Robust covariance: Monte Carlo, n = 100, σ = 0.005°, default (median) start\n");
    println!("| contamination | trials | m-sandwich coverage | m-sandwich var ratio | eq. (11) coverage | eq. (11) var ratio |");
    println!("|---:|---:|---:|---:|---:|---:|");
    for spikes in [0.0, 0.1, 0.2] {
        let c = coverage(4000, 100, spikes, 42);
        println!(
            "| {:.0} % | {} | {:.1} % | {:.2} | {:.1} % | {:.2} |",
            spikes * 100.0,
            c.trials,
            c.m_sandwich.0 * 100.0,
            c.m_sandwich.1,
            c.paper.0 * 100.0,
            c.paper.1
        );
    }
    println!("\n(var ratio = mean reported variance / empirical variance of the estimate; 1 is calibrated.)");
}

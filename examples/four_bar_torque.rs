//! The four-bar's input torque (robots/four_bar.toml) against its closed form, drawn for the
//! book: `cargo run --release --example four_bar_torque -- docs/four-bar-torque.png`.
//!
//! The closed form is the energy method on the closed-form kinematics, written here from the
//! linkage's numbers (robots/four_bar.urdf's comment), not from the program's loop solve: the
//! rocker angle θ4 from Freudenstein's equation (the open branch the scenario starts on), the
//! coupler angle θ3 from the pin B = O4 + c(cos θ4, sin θ4), and the crank torque from the power
//! balance of the one-degree-of-freedom linkage, τ θ̇2 = dE/dt, E = Σ ½ m |v_c|² + ½ I ω² + m g y_c,
//! the rates by central differences of the closed-form positions.

use kinetostat::dynamics::sim::Simulation;
use kinetostat::run::scenario_file::ScenarioFile;
use plotters::prelude::*;
use std::f64::consts::PI;
use std::sync::Arc;

// The linkage (m, kg, kg·m² about the CoM, about Z).
const D: f64 = 0.30;
const A: f64 = 0.10;
const B: f64 = 0.28;
const C: f64 = 0.25;
const G: f64 = 9.81;
/// (mass, CoM in the link frame, izz) of crank, coupler, rocker.
const LINKS: [(f64, [f64; 2], f64); 3] = [
    (0.5, [0.04, 0.008], 6e-4),
    (1.2, [0.12, 0.04], 1.1e-2),
    (0.9, [0.12, -0.01], 5e-3),
];
const OMEGA: f64 = 2.0 * PI;

/// (θ2, θ3, θ4) at time t: Freudenstein, the branch with B above the ground line.
fn angles(t: f64) -> [f64; 3] {
    let t2 = OMEGA * t;
    let (k1, k2, k3) = (
        D / A,
        D / C,
        (A * A - B * B + C * C + D * D) / (2.0 * A * C),
    );
    let aa = t2.cos() - k1 - k2 * t2.cos() + k3;
    let bb = -2.0 * t2.sin();
    let cc = k1 - (k2 + 1.0) * t2.cos() + k3;
    let disc = (bb * bb - 4.0 * aa * cc).sqrt();
    let t4 = 2.0 * ((-bb - disc) / (2.0 * aa)).atan();
    let t4 = if t4 < 0.0 { t4 + 2.0 * PI } else { t4 };
    let pin_b = [D + C * t4.cos(), C * t4.sin()];
    let pin_a = [A * t2.cos(), A * t2.sin()];
    let t3 = (pin_b[1] - pin_a[1]).atan2(pin_b[0] - pin_a[0]);
    [t2, t3, t4]
}

/// Each link's CoM (x, y) and angle at time t.
fn poses(t: f64) -> [([f64; 2], f64); 3] {
    let [t2, t3, t4] = angles(t);
    let at = |o: [f64; 2], th: f64, c: [f64; 2]| {
        [
            o[0] + th.cos() * c[0] - th.sin() * c[1],
            o[1] + th.sin() * c[0] + th.cos() * c[1],
        ]
    };
    let pin_a = [A * t2.cos(), A * t2.sin()];
    [
        (at([0.0, 0.0], t2, LINKS[0].1), t2),
        (at(pin_a, t3, LINKS[1].1), t3),
        (at([D, 0.0], t4, LINKS[2].1), t4),
    ]
}

fn energy(t: f64) -> f64 {
    let h = 1e-6;
    let (p0, p1) = (poses(t - h), poses(t + h));
    let now = poses(t);
    let mut e = 0.0;
    for k in 0..3 {
        let (m, _, i) = LINKS[k];
        let v = [
            (p1[k].0[0] - p0[k].0[0]) / (2.0 * h),
            (p1[k].0[1] - p0[k].0[1]) / (2.0 * h),
        ];
        let w = (p1[k].1 - p0[k].1) / (2.0 * h);
        e += 0.5 * m * (v[0] * v[0] + v[1] * v[1]) + 0.5 * i * w * w + m * G * now[k].0[1];
    }
    e
}

/// The crank torque of the closed form at t.
fn closed_form_torque(t: f64) -> f64 {
    let h = 1e-4;
    let de = (-energy(t + 2.0 * h) + 8.0 * energy(t + h) - 8.0 * energy(t - h)
        + energy(t - 2.0 * h))
        / (12.0 * h);
    de / OMEGA
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "four-bar-torque.png".into());
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/four_bar.toml");
    let f = ScenarioFile::read(&path)?;
    let model = Arc::new(f.model);
    let crank = model
        .joint_index("crank_joint")
        .expect("the four-bar's crank");
    let mut sim = Simulation::new(model.clone(), f.scenario)?;
    let (mut t, mut tau) = (Vec::new(), Vec::new());
    sim.run(|r| {
        t.push(r.time);
        tau.push(r.wrenches[crank].actuation);
        Ok(())
    })?;
    let reference: Vec<(f64, f64)> = t
        .iter()
        .step_by(20)
        .map(|&s| (s, closed_form_torque(s)))
        .collect();
    let worst = t
        .iter()
        .zip(&tau)
        .map(|(&s, &x)| (x - closed_form_torque(s)).abs())
        .fold(0.0f64, f64::max);
    let peak = tau.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    println!(
        "crank torque: peak {peak:.6} N*m; largest |simulated - closed form| over {} instants {worst:.3e} N*m ({:.1e} of the peak)",
        t.len(),
        worst / peak
    );
    let _ =
        plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
    let root = BitMapBackend::new(&out, (1100, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let (lo, hi) = tau
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    let pad = 0.08 * (hi - lo);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "four-bar (robots/four_bar.toml): crank torque, simulated and closed form",
            ("sans-serif", 24),
        )
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(72)
        .build_cartesian_2d(0.0..1.0, (lo - pad)..(hi + pad))?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc("crank torque (N·m)")
        .label_style(("sans-serif", 18))
        .draw()?;
    chart
        .draw_series(LineSeries::new(
            t.iter().copied().zip(tau.iter().copied()),
            BLUE.stroke_width(2),
        ))?
        .label("simulated (kinetostat, dt = 1 ms)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
    chart
        .draw_series(
            reference
                .iter()
                .map(|&(x, y)| Circle::new((x, y), 4, RED.stroke_width(2))),
        )?
        .label("closed form (Freudenstein + energy balance), every 20 ms")
        .legend(|(x, y)| Circle::new((x + 10, y), 4, RED.stroke_width(2)));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", 18))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()?;
    root.present()?;
    println!("wrote {out}");
    Ok(())
}

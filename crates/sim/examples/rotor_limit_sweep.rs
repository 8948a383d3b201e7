//! Tracking against the rotor limit: the paper's V-A and V-B scenarios with the rotor-limit
//! fault (arm 0.25 m, `c_τ` = 0.02 m, hover at 10.85 N per rotor) for a range of
//! per-rotor maxima, with the prioritised allocation (the default) and per-rotor clamping,
//! on the "+" and "X" airframes. Prints each follower's convergence time and saturated
//! control periods.
//!
//! `cargo run --release -p vtol-sim --example rotor_limit_sweep`

use vtol_sim::runner::run;
use vtol_sim::scenario::Scenario;

const SET_POINT: &str = include_str!("../../../scenarios/paper_set_point.toml");
const FORMATION: &str = include_str!("../../../scenarios/paper_formation.toml");

fn main() {
    println!(
        "| scenario | layout | allocation | max rotor thrust (N) | convergence (s) per follower | saturated periods | final ‖e_p‖ max (m) |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (name, text) in [("V-A", SET_POINT), ("V-B", FORMATION)] {
        for layout in ["plus", "x"] {
            for allocation in ["prioritized", "clamp"] {
                for max in [13.0, 15.0, 18.0, 20.0, 22.0, 25.0, 30.0, 40.0, 80.0] {
                    let limits = format!(
                        "\n[faults]\n[faults.rotor_limits]\narm_length_m = 0.25\n\
                         torque_coefficient_m = 0.02\nthrust_coefficient_n_s2_rad2 = 1.0e-5\n\
                         max_thrust_n = {max}\nlayout = \"{layout}\"\nallocation = \"{allocation}\"\n"
                    );
                    let text = text.replace("step_s = 0.001", "step_s = 0.005");
                    let s = Scenario::from_toml_str(&format!("{text}{limits}")).expect("valid");
                    match run(&s) {
                        Ok(r) => {
                            let f = &r.summary.followers;
                            let conv: Vec<String> = f
                                .iter()
                                .map(|f| {
                                    f.convergence_time_s
                                        .map_or("–".into(), |t| format!("{t:.1}"))
                                })
                                .collect();
                            let sat: Vec<String> = f
                                .iter()
                                .map(|f| f.rotor_saturated_periods.to_string())
                                .collect();
                            let err = f
                                .iter()
                                .map(|f| f.final_position_error_m)
                                .fold(0.0, f64::max);
                            println!(
                                "| {name} | {layout} | {allocation} | {max} | {} | {} | {err:.3} |",
                                conv.join(", "),
                                sat.join(", ")
                            );
                        }
                        Err(e) => println!(
                            "| {name} | {layout} | {allocation} | {max} | failed: {e} | | |"
                        ),
                    }
                }
            }
        }
    }
}

//! The rotor-limit fault's `layout` ("plus" | "x") and `allocation` ("prioritized" |
//! "clamp") keys, and what they change: on the paper's V-A with 0.25 m arms and
//! `c_τ = 0.02 m` (hover 10.85 N per rotor), the prioritised allocation converges for every
//! per-rotor maximum from 22 N up on both airframes, while per-rotor clamping does not at
//! 40 N and 80 N (measured with `cargo run --release -p vtol-sim --example
//! rotor_limit_sweep`: the lower limit 0 N binds whatever the maximum, and clamping it
//! changes the collective thrust and turns the moment).

use vtol_sim::runner::run;
use vtol_sim::scenario::Scenario;

const SET_POINT: &str = include_str!("../../../scenarios/paper_set_point.toml");

fn scenario(max: f64, extra: &str) -> Result<Scenario, String> {
    let text = SET_POINT.replace("step_s = 0.001", "step_s = 0.005");
    let limits = format!(
        "\n[faults]\n[faults.rotor_limits]\narm_length_m = 0.25\ntorque_coefficient_m = 0.02\n\
         thrust_coefficient_n_s2_rad2 = 1.0e-5\nmax_thrust_n = {max}\n{extra}\n"
    );
    Scenario::from_toml_str(&format!("{text}{limits}")).map_err(|e| e.to_string())
}

#[test]
fn keys_parse_default_and_refuse() {
    let s = scenario(25.0, "").unwrap();
    let r = s.faults.as_ref().unwrap().rotor_limits.unwrap();
    assert_eq!(r.layout, vtol_formation::faults::Airframe::Plus);
    assert_eq!(
        r.allocation,
        vtol_formation::faults::RotorAllocation::Prioritized
    );
    let s = scenario(25.0, "layout = \"x\"\nallocation = \"clamp\"").unwrap();
    let back = Scenario::from_toml_str(&s.to_toml_string().unwrap()).unwrap();
    assert_eq!(back, s);
    let e = scenario(25.0, "layout = \"hexa\"").unwrap_err();
    assert!(e.contains("layout"), "{e}");
    let e = scenario(25.0, "allocation = \"mixed\"").unwrap_err();
    assert!(e.contains("allocation"), "{e}");
}

#[test]
fn prioritized_allocation_converges_where_clamping_does_not() {
    for layout in ["plus", "x"] {
        for max in [22.0, 25.0, 40.0, 80.0] {
            let s = scenario(max, &format!("layout = \"{layout}\"")).unwrap();
            let r = run(&s).unwrap();
            assert!(
                r.summary.all_converged(),
                "{layout}, {max} N:\n{}",
                r.summary.table()
            );
            assert!(
                r.summary
                    .followers
                    .iter()
                    .all(|f| f.rotor_saturated_periods > 0)
            );
        }
    }
    for max in [40.0, 80.0] {
        let r = run(&scenario(max, "allocation = \"clamp\"").unwrap()).unwrap();
        assert!(!r.summary.all_converged(), "clamp at {max} N converged");
    }
}

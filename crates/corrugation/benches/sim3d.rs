//! 3D model performance: one steady-curving solve, one bogie pass over 24 m and over
//! shorter sections (scaling with profile length). Per-pass cost × passes gives the
//! paper's run time (6 × 48 passes on 2 cores: sets run in parallel).

use corrugation::sim3d::curving::steady_curving;
use corrugation::sim3d::integrate::{run_pass, RailProfiles};
use corrugation::sim3d::test_profile::seeded_profile;
use corrugation::sim3d::vehicle::Vehicle;
use corrugation::sim3d::Sim3dParams;

fn main() {
    divan::main();
}

fn rails(length_m: f64) -> RailProfiles {
    let n = (length_m / 1e-3) as usize;
    let p = seeded_profile(n, 1e-3, 2e-6, 3).heights_m;
    RailProfiles {
        spacing: 1e-3,
        heights: [p.clone(), p],
    }
}

#[divan::bench(sample_count = 3)]
fn steady_state() -> usize {
    let p = Sim3dParams::case_study();
    let veh = Vehicle::new(&p, 54.7 / 3.6).unwrap();
    steady_curving(&veh, p.model.time_step).unwrap().state.len()
}

#[divan::bench(args = [6.0, 12.0, 24.0], sample_count = 3)]
fn bogie_pass(length_m: f64) -> usize {
    let p = Sim3dParams::case_study();
    let veh = Vehicle::new(&p, 54.7 / 3.6).unwrap();
    let st = steady_curving(&veh, p.model.time_step).unwrap();
    let r = rails(length_m);
    run_pass(&veh, &st.state, &r, p.model.time_step, p.model.run_in)
        .unwrap()
        .steps
}

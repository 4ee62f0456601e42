//! `wavelength` uses the 3D model's own sleeper-bay interpolation and unsprung mass
//! (issue 13): Fig. 17 of the paper puts the dominant frequency at 130 Hz.

use std::process::Command;

fn json(args: &[&str]) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn default_fig17_uses_the_models_interpolation_and_mass() {
    let v = json(&["wavelength", "--json"]);
    assert_eq!(v["bay_interpolation"], "receptance");
    assert_eq!(v["position"], "average");
    assert_eq!(v["unsprung_mass_kg"], 800.0);
    // Issue 13: 100-165 Hz under the documented interpretation (paper 130 Hz; the
    // bay-rms force spectrum of the Appendix B fits gives 139 Hz).
    let f = v["dominant_frequency_hz"].as_f64().unwrap();
    assert!((100.0..=165.0).contains(&f), "{f}");
}

#[test]
fn the_force_of_the_averaged_receptance_is_not_the_averaged_force() {
    // The mid-bay set alone (w = 1/2 of the receptance blend, the tool's former
    // "average") peaks near 189 Hz; the rigid wheelset's ~408 kg per contact near
    // 196 Hz: both outside the band the paper's Fig. 17 supports.
    let mid = json(&["wavelength", "--json", "--position", "mid-bay"]);
    let f = mid["dominant_frequency_hz"].as_f64().unwrap();
    assert!(f > 165.0, "{f}");
    let light = json(&["wavelength", "--json", "--unsprung-mass-kg", "408"]);
    let f = light["dominant_frequency_hz"].as_f64().unwrap();
    assert!(f > 165.0, "{f}");
}

#[test]
fn single_positions_print_without_a_bay_interpolation() {
    // mid-span and on-sleeper sets are single positions: no bay rms and (for the
    // measured-like single sets) no interpolation, printed as JSON null, not refused.
    for position in ["midspan", "sleeper"] {
        let v = json(&["wavelength", "--json", "--position", position]);
        assert!(v["bay_positions"].is_null(), "{position}: {v}");
        assert!(v["bay_interpolation"].is_null(), "{position}: {v}");
        assert!(v["dominant_frequency_hz"].as_f64().unwrap() > 0.0);
    }
}

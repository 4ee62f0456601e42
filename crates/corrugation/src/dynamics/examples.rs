//! The synthetic example receptances of the case-study site (examples/receptance/ at
//! the repository root), embedded so that the case study runs from any directory.
//! They are **synthetic**: [`super::synthetic::example_files`] with its seeds.

use super::RailSet;

/// (file name, contents) as committed in examples/receptance/.
pub const FILES: [(&str, &str); 4] = [
    (
        "vertical_midspan.csv",
        include_str!("../../../../examples/receptance/vertical_midspan.csv"),
    ),
    (
        "vertical_sleeper.csv",
        include_str!("../../../../examples/receptance/vertical_sleeper.csv"),
    ),
    (
        "lateral_midspan.csv",
        include_str!("../../../../examples/receptance/lateral_midspan.csv"),
    ),
    (
        "lateral_sleeper.csv",
        include_str!("../../../../examples/receptance/lateral_sleeper.csv"),
    ),
];

/// Contents of the example receptance of `set`.
pub fn file(set: RailSet) -> &'static str {
    let name = format!("{}.csv", set.name());
    FILES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .expect("every set has an example file")
}

#[cfg(test)]
mod tests {
    #[test]
    fn committed_files_match_the_generator() {
        let generated = super::super::synthetic::example_files().unwrap();
        for ((name, text), (cname, ctext)) in generated.iter().zip(super::FILES) {
            assert_eq!(name, cname);
            assert!(text == ctext, "{name} differs from the generator: run `corrugation generate-receptances --out examples/receptance`");
        }
    }
}

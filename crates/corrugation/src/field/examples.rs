//! The synthetic example data of the case-study site (examples/ at the repository
//! root), embedded in the library so that the case study runs from any directory.
//! See examples/README.md: these are **synthetic**, produced by
//! [`super::synthetic`] with its default seeds.

/// (file name, contents) of the example files, as committed in examples/.
pub const FILES: [(&str, &str); 6] = [
    (
        "campaign.toml",
        include_str!("../../../../examples/campaign.toml"),
    ),
    (
        "profile_00_months.csv",
        include_str!("../../../../examples/profile_00_months.csv"),
    ),
    (
        "profile_03_months.csv",
        include_str!("../../../../examples/profile_03_months.csv"),
    ),
    (
        "profile_06_months.csv",
        include_str!("../../../../examples/profile_06_months.csv"),
    ),
    (
        "profile_09_months.csv",
        include_str!("../../../../examples/profile_09_months.csv"),
    ),
    (
        "speeds.csv",
        include_str!("../../../../examples/speeds.csv"),
    ),
];

/// Contents of an embedded example file by name.
pub fn file(name: &str) -> Option<&'static str> {
    FILES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

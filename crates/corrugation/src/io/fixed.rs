//! Fixed-decimal text for data files (profiles, snapshots): the same characters as
//! `format!("{:.N}", v)`, written without the formatting machinery.
//!
//! Why: a 2D run writes 21 profile snapshots; with `format!` per value, text took
//! more time than the 3000 passes of a 12 m replay (perf: 27 % of the process in
//! `Profile::to_csv`, most of it in exact float-to-decimal conversion and one
//! allocation per row).
//!
//! How it stays exact: `t = |v|·10^N` is computed in floating point, within half an
//! ulp of the exact product. Rounding `t` to the nearest integer then gives the same
//! integer as rounding the exact product, unless the fraction of `t` is within the
//! error of one half. Such values (and large or non-finite ones) go to `format!`, so
//! the output is always the standard library's.

use std::fmt::Write;

/// Largest `|v|·10^N` handled here: its ulp (1.2e-4) is far below [`TIE_MARGIN`].
const MAX_SCALED: f64 = 1e12;
/// Fractions of `t` this close to one half are left to the exact formatter: the
/// floating-point product is within 0.5 ulp ≤ 6e-5 of the exact one.
const TIE_MARGIN: f64 = 1e-3;
/// 10^N for the supported decimals.
const POW10: [u64; 10] = [
    1,
    10,
    100,
    1_000,
    10_000,
    100_000,
    1_000_000,
    10_000_000,
    100_000_000,
    1_000_000_000,
];

/// Appends `v` with `decimals` (≤ 9) digits after the point; the text equals
/// `format!("{v:.decimals$}")` for every `v` (including `-0.0` and values that
/// round to zero, which keep their minus sign, as the standard library writes).
pub fn push_fixed(out: &mut String, v: f64, decimals: usize) {
    let Some(scale) = POW10.get(decimals).copied() else {
        let _ = write!(out, "{v:.decimals$}");
        return;
    };
    let t = v.abs() * scale as f64;
    if !(t < MAX_SCALED) {
        let _ = write!(out, "{v:.decimals$}");
        return;
    }
    // floor(t + ½) without a libm call; `t + 0.5` adds at most another half ulp.
    let n = (t + 0.5) as u64;
    if ((t - n as f64).abs() - 0.5).abs() < TIE_MARGIN {
        let _ = write!(out, "{v:.decimals$}");
        return;
    }
    if v.is_sign_negative() {
        out.push('-');
    }
    push_digits(out, n / scale, 1);
    if decimals > 0 {
        out.push('.');
        push_digits(out, n % scale, decimals);
    }
}

/// Appends `n` in decimal with at least `width` digits (leading zeros).
fn push_digits(out: &mut String, mut n: u64, width: usize) {
    let mut buf = [b'0'; 20];
    let mut i = buf.len();
    while n > 0 {
        i -= 1;
        buf[i] = b'0' + (n % 10) as u8;
        n /= 10;
    }
    let start = i.min(buf.len() - width);
    for &b in &buf[start..] {
        out.push(b as char);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn fixed(v: f64, decimals: usize) -> String {
        let mut s = String::new();
        push_fixed(&mut s, v, decimals);
        s
    }

    #[test]
    fn edge_values_match_the_standard_formatter() {
        let values = [
            0.0,
            -0.0,
            -1e-9,
            1e-9,
            0.5,
            1.5,
            2.5,
            0.0000005,
            0.0000015,
            0.1234565,
            999_999.999_999_5,
            -423.6,
            1e6,
            123_456.789,
            1e13,
            -1e300,
            f64::MIN_POSITIVE,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for v in values {
            for d in [0, 1, 3, 6, 9, 12] {
                assert_eq!(fixed(v, d), format!("{v:.d$}"), "v = {v:e}, {d} decimals");
            }
        }
    }

    #[test]
    fn profile_like_values_match_the_standard_formatter() {
        // Distances i·1 mm and heights of ±500 µm: the values a profile file holds.
        for i in 0..200_000u32 {
            let x = i as f64 * 1e-3;
            let h = ((i as f64) * 0.618_033_988_7).sin() * 500.0;
            assert_eq!(fixed(x, 6), format!("{x:.6}"));
            assert_eq!(fixed(h, 6), format!("{h:.6}"));
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4000))]
        #[test]
        fn random_values_match_the_standard_formatter(
            mantissa in -1.0f64..1.0,
            exponent in -12i32..14,
            decimals in 0usize..10,
        ) {
            let v = mantissa * 10f64.powi(exponent);
            prop_assert_eq!(fixed(v, decimals), format!("{v:.decimals$}"));
        }

        #[test]
        fn arbitrary_bits_match_the_standard_formatter(bits in any::<u64>(), decimals in 0usize..10) {
            let v = f64::from_bits(bits);
            prop_assert_eq!(fixed(v, decimals), format!("{v:.decimals$}"));
        }
    }
}

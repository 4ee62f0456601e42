//! Named choices (command-line values such as `--law fastsim`): a type's names and
//! its `FromStr`, declared once by [`named!`].

/// A type chosen by name.
pub trait Named: Sized {
    /// Every name, in the order of the documentation.
    const NAMES: &'static [&'static str];
}

/// `named!(Type, "key", ["name" => value, …])`: [`Named`] and `FromStr` (an unknown
/// name is an error naming `key` and the names).
macro_rules! named {
    ($t:ty, $key:literal, [$($name:literal => $value:expr),+ $(,)?]) => {
        impl $crate::named::Named for $t {
            const NAMES: &'static [&'static str] = &[$($name),+];
        }

        impl std::str::FromStr for $t {
            type Err = $crate::Error;

            fn from_str(s: &str) -> $crate::Result<Self> {
                match s {
                    $($name => Ok($value),)+
                    _ => Err($crate::Error::param(
                        $key,
                        format!(
                            "unknown `{}`; one of {}",
                            $crate::error::excerpt(s),
                            <$t as $crate::named::Named>::NAMES.join(", ")
                        ),
                    )),
                }
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use crate::contact::study::LawName;
    use crate::contact::Bound;

    #[test]
    fn names_parse_to_their_values_and_unknown_names_are_errors() {
        assert_eq!("elliptic".parse::<Bound>().unwrap(), Bound::Elliptic);
        assert_eq!("she".parse::<LawName>().unwrap(), LawName::She);
        let e = "bogus".parse::<Bound>().unwrap_err().to_string();
        assert!(
            e.contains("`bound`") && e.contains("parabolic, elliptic"),
            "{e}"
        );
    }
}

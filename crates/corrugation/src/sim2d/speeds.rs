//! Pass speeds of a simulation: drawn from the site's distribution with an explicit
//! seed, or replayed from a speed log in file order (cycling when the run is longer
//! than the log). A stream can be re-positioned to any pass, which is what a resumed
//! run needs to continue with exactly the speeds of an uninterrupted one.

use crate::error::{require_positive, Error, Result};
use crate::speed::SpeedDistribution;
use rand::SeedableRng;
use rand_pcg::Pcg64;

/// Where the pass speeds come from (m/s).
#[derive(Debug, Clone, PartialEq)]
pub enum SpeedSource {
    /// Independent draws from a distribution, seeded.
    Random {
        distribution: SpeedDistribution,
        seed: u64,
    },
    /// A logged sequence, replayed in order and cycled.
    Log(Vec<f64>),
}

impl SpeedSource {
    /// A log source; every speed must be finite and > 0.
    pub fn log(speeds: Vec<f64>) -> Result<Self> {
        if speeds.is_empty() {
            return Err(Error::param("speed_log", "is empty"));
        }
        for (i, &v) in speeds.iter().enumerate() {
            require_positive(&format!("speed_log[{i}]"), v)?;
        }
        Ok(SpeedSource::Log(speeds))
    }

    /// A stream positioned at pass `start` (0-based).
    pub fn stream(&self, start: u64) -> SpeedStream {
        let mut s = SpeedStream {
            source: self.clone(),
            rng: match self {
                SpeedSource::Random { seed, .. } => Some(Pcg64::seed_from_u64(*seed)),
                SpeedSource::Log(_) => None,
            },
            index: 0,
        };
        match self {
            // Draws consume a variable number of random words (rejection), so the
            // stream is re-positioned by replaying the draws: ~10 ns each.
            SpeedSource::Random { .. } => (0..start).for_each(|_| {
                s.next_speed();
            }),
            SpeedSource::Log(_) => s.index = start,
        }
        s
    }

    /// For people (reports, JSON): the distribution in km/h and its seed, or the log.
    pub fn summary(&self) -> String {
        match self {
            SpeedSource::Random { distribution, seed } => format!(
                "random draws from {}, seed {seed}",
                distribution.describe_kmh()
            ),
            SpeedSource::Log(v) => format!("speed log of {} passes, replayed in order", v.len()),
        }
    }

    /// A short description for fingerprints (exact: internal representation, m/s).
    pub fn describe(&self) -> String {
        match self {
            SpeedSource::Random { distribution, seed } => {
                format!("random {distribution:?} seed {seed}")
            }
            SpeedSource::Log(v) => {
                let bits: u64 = v.iter().fold(0xcbf2_9ce4_8422_2325, |h, x| {
                    fnv(h, &x.to_bits().to_le_bytes())
                });
                format!("log of {} speeds, hash {bits:016x}", v.len())
            }
        }
    }
}

/// A positioned sequence of pass speeds.
pub struct SpeedStream {
    source: SpeedSource,
    rng: Option<Pcg64>,
    index: u64,
}

impl SpeedStream {
    /// The speed of the next pass (m/s).
    pub fn next_speed(&mut self) -> f64 {
        let v = match (&self.source, self.rng.as_mut()) {
            (SpeedSource::Random { distribution, .. }, Some(rng)) => distribution.sample(rng),
            (SpeedSource::Log(log), _) => log[(self.index % log.len() as u64) as usize],
            (SpeedSource::Random { .. }, None) => unreachable!("random streams own an rng"),
        };
        self.index += 1;
        v
    }
}

/// FNV-1a, for fingerprints (not security).
pub(crate) fn fnv(mut h: u64, bytes: &[u8]) -> u64 {
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repositioned_streams_continue_identically() {
        let src = SpeedSource::Random {
            distribution: SpeedDistribution::normal(15.0, 1.3).unwrap(),
            seed: 7,
        };
        let mut a = src.stream(0);
        let all: Vec<f64> = (0..100).map(|_| a.next_speed()).collect();
        let mut b = src.stream(60);
        for &v in &all[60..] {
            assert_eq!(b.next_speed().to_bits(), v.to_bits());
        }
        let log = SpeedSource::log(vec![10.0, 11.0, 12.0]).unwrap();
        let mut c = log.stream(4);
        assert_eq!(
            (c.next_speed(), c.next_speed(), c.next_speed()),
            (11.0, 12.0, 10.0)
        );
        assert!(SpeedSource::log(vec![10.0, 0.0]).is_err());
        assert!(SpeedSource::log(vec![-1.0]).is_err());
        assert!(SpeedSource::log(vec![]).is_err());
    }
}

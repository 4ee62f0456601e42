//! The pass loop of the 2D model: each simulated pass takes the next speed, excites
//! the modes from the current profile and wears it (Eq. 6, 19, 20); snapshots of the
//! dominant peak are taken every K passes; the whole state can be saved and resumed
//! so that an interrupted run finishes with exactly the bits of an uninterrupted one.

use super::fast::PeriodicSpectrum;
use super::kernel::{pass_in_place_modes, Hold, ModeStep};
use super::nonlinear::HertzContact;
use super::peak::{fitted_growth_rate, BandSpectrum};
use super::speeds::{fnv, SpeedSource};
use crate::error::{require_in_range, require_positive, Error, Result};
use crate::growth::GrowthModel;
use crate::io::Profile;
use rayon::prelude::*;

/// How a pass is computed.
#[derive(Debug, Clone, PartialEq)]
pub enum Method {
    /// Linear model in the time domain, each pass from rest at the profile start.
    TimeDomain,
    /// Linear model, spectral multiplication: exact for a periodic profile.
    Periodic,
    /// Nonlinear Hertz contact with loss of contact, wear from frictional power.
    Hertz(HertzContact),
}

/// What to simulate.
#[derive(Debug, Clone, PartialEq)]
pub struct RunConfig {
    /// Simulated passes (each stands for `accel` wheelset passes), ≥ 1.
    pub passes: u64,
    /// Accelerated-wear factor A ≥ 1.
    pub accel: f64,
    /// Take a snapshot (peak history, observer event) every this many simulated
    /// passes; the first and the last pass are always taken.
    pub snapshot_every: u64,
    pub method: Method,
    /// Band of the dominant-peak analysis (m), the paper's 30–300 mm band-pass.
    pub band_m: (f64, f64),
}

impl RunConfig {
    /// Validates the numbers a user typed.
    pub fn validate(&self) -> Result<()> {
        if self.passes == 0 {
            return Err(Error::param("passes", "must be ≥ 1"));
        }
        if !(self.accel >= 1.0) || !self.accel.is_finite() {
            return Err(Error::param(
                "accel",
                format!("must be finite and ≥ 1 (one simulated pass stands for A wheelset passes), got {}", self.accel),
            ));
        }
        if self.snapshot_every == 0 {
            return Err(Error::param("snapshot_every", "must be ≥ 1"));
        }
        require_positive("band_min_m", self.band_m.0)?;
        require_in_range("band_max_m", self.band_m.1, self.band_m.0, f64::MAX)?;
        if let Method::Hertz(h) = &self.method {
            h.validate()?;
        }
        Ok(())
    }
}

/// One point of the dominant-peak history.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// Simulated passes done.
    pub simulated_passes: u64,
    /// Wheelset passes represented (simulated × A).
    pub wheelset_passes: f64,
    /// The band spectrum of the analysed part of the profile.
    pub spectrum: BandSpectrum,
}

impl Snapshot {
    /// (wavelength, amplitude) of the largest bin.
    pub fn peak(&self) -> (f64, f64) {
        self.spectrum
            .peak_index()
            .map(|i| {
                (
                    self.spectrum.wavelengths_m[i],
                    self.spectrum.amplitudes_m[i],
                )
            })
            .unwrap_or((f64::NAN, 0.0))
    }
}

/// The profile state of a run.
#[derive(Debug, Clone, PartialEq)]
enum State {
    Heights(Vec<f64>),
    Spectrum(PeriodicSpectrum),
}

/// A running (or resumable) 2D simulation.
#[derive(Debug, Clone)]
pub struct Simulation {
    model: GrowthModel,
    config: RunConfig,
    speeds: SpeedSource,
    start_m: f64,
    spacing_m: f64,
    /// Samples skipped at the profile start by the peak analysis: there every pass
    /// starts from rest, and the growth differs until the start transient has decayed.
    lead_in: usize,
    state: State,
    done: u64,
    history: Vec<Snapshot>,
    fingerprint: u64,
}

/// Summary of a finished run.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    pub simulated_passes: u64,
    pub wheelset_passes: f64,
    /// Exponential fit of the dominant component's amplitude over the snapshots
    /// (per wheelset pass, Eq. 1).
    pub peak_growth_rate: f64,
    /// From first and last snapshot only: (A_end/A_0)^(1/N) − 1.
    pub endpoint_growth_rate: f64,
    /// Wavelength of the dominant component at the end (m).
    pub dominant_wavelength_m: f64,
    pub initial_peak_m: f64,
    pub final_peak_m: f64,
}

impl Simulation {
    /// A new run from `profile` (uniform spacing checked by the reader or
    /// [`Profile::new`]).
    pub fn new(
        model: &GrowthModel,
        profile: &Profile,
        speeds: SpeedSource,
        config: RunConfig,
    ) -> Result<Self> {
        config.validate()?;
        let n = profile.heights_m.len();
        if n < 16 {
            return Err(Error::param("profile", "needs at least 16 samples"));
        }
        let mean_speed = match &speeds {
            SpeedSource::Random { distribution, .. } => distribution.mean(),
            SpeedSource::Log(v) => v.iter().sum::<f64>() / v.len() as f64,
        };
        // Transient e^{−ζωt} below 1e-3 (ln 1000 = 6.9 time constants) at the mean speed.
        let decay_rate = model
            .modes
            .iter()
            .map(|m| m.zeta * m.omega)
            .fold(f64::INFINITY, f64::min);
        let lead_distance = 1000f64.ln() * mean_speed / decay_rate;
        let lead_in = match config.method {
            Method::Periodic => 0,
            _ => ((lead_distance / profile.spacing_m).ceil() as usize).min(n / 2),
        };
        let state = match config.method {
            Method::Periodic => State::Spectrum(PeriodicSpectrum::from_heights(
                &profile.heights_m,
                profile.spacing_m,
            )),
            _ => State::Heights(profile.heights_m.clone()),
        };
        let fingerprint = fingerprint(model, profile, &speeds, &config);
        let mut sim = Simulation {
            model: model.clone(),
            config,
            speeds,
            start_m: profile.start_m,
            spacing_m: profile.spacing_m,
            lead_in,
            state,
            done: 0,
            history: Vec::new(),
            fingerprint,
        };
        sim.take_snapshot();
        // Checked before any pass: a band that holds no wavelength of the analysed
        // record would only fail at the end of the run.
        if sim.history[0].spectrum.wavelengths_m.is_empty() {
            let length_m = (n - lead_in) as f64 * profile.spacing_m;
            return Err(Error::param(
                "band",
                format!(
                    "{}-{} mm holds no wavelength of the analysed profile ({length_m} m at {} m spacing: its wavelengths are {length_m} m / k, k = 1..{})",
                    sim.config.band_m.0 * 1e3,
                    sim.config.band_m.1 * 1e3,
                    profile.spacing_m,
                    (n - lead_in) / 2
                ),
            ));
        }
        Ok(sim)
    }

    /// Simulated passes done so far.
    pub fn done(&self) -> u64 {
        self.done
    }

    pub fn config(&self) -> &RunConfig {
        &self.config
    }

    /// Whether all passes are done.
    pub fn finished(&self) -> bool {
        self.done >= self.config.passes
    }

    /// The dominant-peak history so far.
    pub fn history(&self) -> &[Snapshot] {
        &self.history
    }

    /// Distance where the peak analysis starts (m).
    pub fn analysis_start_m(&self) -> f64 {
        self.start_m + self.lead_in as f64 * self.spacing_m
    }

    /// The current profile.
    pub fn profile(&self) -> Profile {
        Profile {
            start_m: self.start_m,
            spacing_m: self.spacing_m,
            heights_m: self.heights(),
        }
    }

    fn heights(&self) -> Vec<f64> {
        match &self.state {
            State::Heights(z) => z.clone(),
            State::Spectrum(s) => s.heights(),
        }
    }

    /// Runs passes until done or `stop()` is true; `observer` is called after every
    /// pass (with `true` when a snapshot was just taken). Returns whether finished.
    pub fn run(
        &mut self,
        stop: &dyn Fn() -> bool,
        observer: &mut dyn FnMut(&Simulation, bool),
    ) -> bool {
        let mut stream = self.speeds.stream(self.done);
        while !self.finished() {
            if stop() {
                return false;
            }
            let v = stream.next_speed();
            self.pass(v);
            self.done += 1;
            let snap = self.done.is_multiple_of(self.config.snapshot_every) || self.finished();
            if snap {
                self.take_snapshot();
            }
            observer(self, snap);
        }
        true
    }

    /// One simulated pass at speed `v` (m/s).
    fn pass(&mut self, v: f64) {
        let h = self.spacing_m / v;
        let gain = self.config.accel * self.model.kb;
        match (&mut self.state, &self.config.method) {
            (State::Spectrum(s), _) => s.pass(&self.model, v, self.config.accel),
            (State::Heights(z), Method::Hertz(c)) => {
                c.pass(&self.model, z, h, self.config.accel);
            }
            (State::Heights(z), _) => {
                let steps: Vec<ModeStep> = self
                    .model
                    .modes
                    .iter()
                    .map(|m| ModeStep::new(m.kc, m.omega, m.zeta, h, Hold::FirstOrder))
                    .collect();
                // Up to 4 modes: one fused sweep (their recursions interleaved, no
                // response vectors); more: modes in parallel. Both sum the responses
                // in mode order, so the bits are the same either way and do not
                // depend on the thread count.
                if let [s] = steps[..] {
                    s.pass_in_place(z, gain);
                } else if let Ok(s) = <&[ModeStep; 2]>::try_from(&steps[..]) {
                    pass_in_place_modes(s, z, gain);
                } else if let Ok(s) = <&[ModeStep; 3]>::try_from(&steps[..]) {
                    pass_in_place_modes(s, z, gain);
                } else if let Ok(s) = <&[ModeStep; 4]>::try_from(&steps[..]) {
                    pass_in_place_modes(s, z, gain);
                } else {
                    // Modes in parallel; their responses summed in mode order so the
                    // bits do not depend on the thread count.
                    let responses: Vec<Vec<f64>> = steps
                        .par_iter()
                        .map(|s| {
                            let mut u = vec![0.0; z.len()];
                            s.respond(z, &mut u);
                            u
                        })
                        .collect();
                    for (k, zk) in z.iter_mut().enumerate() {
                        let sum: f64 = responses.iter().map(|u| u[k]).sum();
                        *zk += gain * (*zk + sum);
                    }
                }
            }
        }
    }

    fn take_snapshot(&mut self) {
        if self.history.last().map(|s| s.simulated_passes) == Some(self.done) {
            return;
        }
        let z = self.heights();
        let spectrum = BandSpectrum::of(
            &z[self.lead_in..],
            self.spacing_m,
            self.config.band_m.0,
            self.config.band_m.1,
        );
        self.history.push(Snapshot {
            simulated_passes: self.done,
            wheelset_passes: self.done as f64 * self.config.accel,
            spectrum,
        });
    }

    /// The summary (meaningful once at least two snapshots exist).
    pub fn outcome(&self) -> Result<Outcome> {
        let last = self
            .history
            .last()
            .ok_or_else(|| Error::Numerical("no snapshot".into()))?;
        let first = &self.history[0];
        let j = last
            .spectrum
            .peak_index()
            .ok_or_else(|| Error::param("band", "contains no wavelength of the profile"))?;
        // The component dominant at the end, followed through the run.
        let track: Vec<(f64, f64)> = self
            .history
            .iter()
            .map(|s| (s.wheelset_passes, s.spectrum.amplitudes_m[j]))
            .collect();
        let n = last.wheelset_passes - first.wheelset_passes;
        let (a0, a1) = (track[0].1, track[track.len() - 1].1);
        Ok(Outcome {
            simulated_passes: self.done,
            wheelset_passes: last.wheelset_passes,
            peak_growth_rate: fitted_growth_rate(&track).unwrap_or(f64::NAN),
            endpoint_growth_rate: if n > 0.0 && a0 > 0.0 {
                ((a1 / a0).ln() / n).exp_m1()
            } else {
                f64::NAN
            },
            dominant_wavelength_m: last.spectrum.wavelengths_m[j],
            initial_peak_m: first.peak().1,
            final_peak_m: last.peak().1,
        })
    }

    /// The complete state as bytes (a checkpoint), restored by [`Simulation::resume`].
    pub fn checkpoint_bytes(&self) -> Vec<u8> {
        let mut b = Vec::new();
        b.extend_from_slice(CHECKPOINT_MAGIC);
        put_u64(&mut b, self.fingerprint);
        put_u64(&mut b, self.done);
        let values: Vec<f64> = match &self.state {
            State::Heights(z) => z.clone(),
            State::Spectrum(s) => s.bins.iter().flat_map(|c| [c.re, c.im]).collect(),
        };
        put_f64s(&mut b, &values);
        put_u64(&mut b, self.history.len() as u64);
        for s in &self.history {
            put_u64(&mut b, s.simulated_passes);
            put_f64s(&mut b, &s.spectrum.wavelengths_m);
            put_f64s(&mut b, &s.spectrum.amplitudes_m);
        }
        let sum = checksum(&b);
        put_u64(&mut b, sum);
        b
    }

    /// Continues a run from a checkpoint written by the same inputs (the fingerprint
    /// of model, profile, speeds and configuration must match). The checksum, then
    /// the structure are checked: the pass count within the run, the state and every
    /// snapshot of the sizes of this run, the snapshots exactly those the schedule
    /// takes up to that pass, the first equal to this run's initial one.
    pub fn resume(
        model: &GrowthModel,
        profile: &Profile,
        speeds: SpeedSource,
        config: RunConfig,
        bytes: &[u8],
    ) -> Result<Self> {
        let mut sim = Simulation::new(model, profile, speeds, config)?;
        let bad = |m: &str| Error::param("resume", format!("checkpoint {m}"));
        if bytes.len() < CHECKPOINT_MAGIC.len() + 8 || !bytes.starts_with(&CHECKPOINT_MAGIC[..8]) {
            return Err(bad("is not a simulate-2d checkpoint"));
        }
        if !bytes.starts_with(CHECKPOINT_MAGIC) {
            return Err(bad("is of another format version"));
        }
        let (body, sum) = bytes.split_at(bytes.len() - 8);
        if checksum(body).to_le_bytes() != sum {
            return Err(bad("is corrupt (checksum mismatch)"));
        }
        let mut r = Reader {
            b: body,
            at: CHECKPOINT_MAGIC.len(),
        };
        let truncated = || bad("is truncated");
        let fp = r.u64().ok_or_else(truncated)?;
        if fp != sim.fingerprint {
            return Err(bad(
                "was written with other inputs (site, profile, speeds, passes, accel, seed, snapshot interval or contact)",
            ));
        }
        let done = r.u64().ok_or_else(truncated)?;
        if done > sim.config.passes {
            return Err(bad(&format!(
                "says {done} passes done, more than the run's {}",
                sim.config.passes
            )));
        }
        let values = r.f64s().ok_or_else(truncated)?;
        if values.iter().any(|v| !v.is_finite()) {
            return Err(bad("holds a non-finite profile value"));
        }
        match &mut sim.state {
            State::Heights(z) if values.len() == z.len() => z.copy_from_slice(&values),
            State::Spectrum(s) if values.len() == 2 * s.bins.len() => {
                for (c, v) in s.bins.iter_mut().zip(values.chunks_exact(2)) {
                    *c = num_complex::Complex64::new(v[0], v[1]);
                }
            }
            _ => return Err(bad("has a profile state of the wrong size")),
        }
        let expected = sim.snapshot_schedule(done);
        let count = r.u64().ok_or_else(truncated)?;
        if count != expected.len() as u64 {
            return Err(bad(&format!(
                "holds {count} snapshots, the run takes {} up to pass {done}",
                expected.len()
            )));
        }
        let initial = sim.history[0].clone();
        let mut history = Vec::with_capacity(expected.len());
        for &passes in &expected {
            let simulated_passes = r.u64().ok_or_else(truncated)?;
            let wavelengths_m = r.f64s().ok_or_else(truncated)?;
            let amplitudes_m = r.f64s().ok_or_else(truncated)?;
            if simulated_passes != passes {
                return Err(bad(&format!(
                    "has a snapshot at pass {simulated_passes} where the run takes one at pass {passes}"
                )));
            }
            if wavelengths_m != initial.spectrum.wavelengths_m
                || amplitudes_m.len() != wavelengths_m.len()
                || amplitudes_m.iter().any(|a| !(a.is_finite() && *a >= 0.0))
            {
                return Err(bad(&format!(
                    "has a snapshot spectrum (pass {passes}) that is not of this run's band"
                )));
            }
            history.push(Snapshot {
                simulated_passes,
                wheelset_passes: simulated_passes as f64 * sim.config.accel,
                spectrum: BandSpectrum {
                    wavelengths_m,
                    amplitudes_m,
                },
            });
        }
        if history[0] != initial {
            return Err(bad("has an initial snapshot that is not this run's"));
        }
        if r.at != body.len() {
            return Err(bad("has trailing bytes"));
        }
        sim.done = done;
        sim.history = history;
        Ok(sim)
    }

    /// The simulated-pass counts at which snapshots exist once `done` passes are done:
    /// the start, every `snapshot_every`, and the last pass.
    fn snapshot_schedule(&self, done: u64) -> Vec<u64> {
        let every = self.config.snapshot_every;
        let mut at: Vec<u64> = (0..=done / every).map(|k| k * every).collect();
        if done == self.config.passes && at.last() != Some(&done) {
            at.push(done);
        }
        at
    }
}

/// FNV-1a (64 bit) of the checkpoint bytes: every step h ← (h ⊕ byte)·p is a bijection
/// of h, so a change of any single byte always changes the sum.
pub(crate) fn checksum(bytes: &[u8]) -> u64 {
    fnv(0xcbf2_9ce4_8422_2325, bytes)
}

/// Leading bytes of a checkpoint file (format version 2: version 1 with a trailing
/// checksum).
const CHECKPOINT_MAGIC: &[u8] = b"CORR2DCK\x02";

fn put_u64(b: &mut Vec<u8>, v: u64) {
    b.extend_from_slice(&v.to_le_bytes());
}

fn put_f64s(b: &mut Vec<u8>, v: &[f64]) {
    put_u64(b, v.len() as u64);
    for x in v {
        b.extend_from_slice(&x.to_bits().to_le_bytes());
    }
}

struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Option<&[u8]> {
        let s = self.b.get(self.at..self.at.checked_add(n)?)?;
        self.at += n;
        Some(s)
    }
    fn u64(&mut self) -> Option<u64> {
        Some(u64::from_le_bytes(self.take(8)?.try_into().ok()?))
    }
    fn f64s(&mut self) -> Option<Vec<f64>> {
        let n = self.u64()? as usize;
        let bytes = self.take(n.checked_mul(8)?)?;
        Some(
            bytes
                .chunks_exact(8)
                .map(|c| f64::from_bits(u64::from_le_bytes(c.try_into().expect("8 bytes"))))
                .collect(),
        )
    }
}

/// Hash of everything that determines the result.
fn fingerprint(
    model: &GrowthModel,
    profile: &Profile,
    speeds: &SpeedSource,
    config: &RunConfig,
) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325;
    let text = format!("{model:?}|{}|{config:?}", speeds.describe());
    h = fnv(h, text.as_bytes());
    h = fnv(h, &profile.start_m.to_bits().to_le_bytes());
    h = fnv(h, &profile.spacing_m.to_bits().to_le_bytes());
    for z in &profile.heights_m {
        h = fnv(h, &z.to_bits().to_le_bytes());
    }
    h
}

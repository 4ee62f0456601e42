//! Global minimisation over a box: seeded particle swarms from several starts, each
//! refined by Nelder–Mead (argmin's `ParticleSwarm` and `NelderMead`).
//!
//! Why this method: Gr is multimodal in the decision variables (a class can sit on
//! either side of a resonance; classes can swap), so a local method alone is not
//! enough; the swarm explores, the simplex polishes the best point to the precision a
//! swarm reaches only slowly. The starts run in parallel, each with its own RNG
//! seeded from (seed, start), and the best is chosen by (cost, start index), so the
//! result is the same bits on any thread count.

use crate::error::{Error, Result};
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use argmin::solver::particleswarm::ParticleSwarm;
use rand::SeedableRng;
use rayon::prelude::*;

/// Effort of the search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchOptions {
    /// Independent swarms.
    pub starts: usize,
    /// Particles per swarm.
    pub particles: usize,
    /// Swarm iterations.
    pub iterations: u64,
    /// Nelder–Mead iterations of the local refinement.
    pub refine_iterations: u64,
    pub seed: u64,
}

impl Default for SearchOptions {
    /// 4 × 24 particles × 40 iterations + 4 × 150 simplex steps: about 5,000 cost
    /// evaluations, enough for the 0.5 % grid test up to 3 classes (tests/benches).
    fn default() -> Self {
        SearchOptions {
            starts: 4,
            particles: 24,
            iterations: 40,
            refine_iterations: 150,
            seed: 1,
        }
    }
}

/// The best point found and its cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Minimum {
    pub x: Vec<f64>,
    pub cost: f64,
    /// Cost evaluations spent (all starts).
    pub evaluations: usize,
}

struct Objective<'a, F> {
    f: &'a F,
    lo: &'a [f64],
    hi: &'a [f64],
}

impl<F: Fn(&[f64]) -> f64 + Sync> CostFunction for Objective<'_, F> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, p: &Self::Param) -> std::result::Result<f64, argmin::core::Error> {
        // The simplex may step outside the box: evaluate at the clamped point.
        let x = clamp(p, self.lo, self.hi);
        let c = (self.f)(&x);
        Ok(if c.is_nan() { f64::INFINITY } else { c })
    }
}

fn clamp(p: &[f64], lo: &[f64], hi: &[f64]) -> Vec<f64> {
    p.iter()
        .zip(lo.iter().zip(hi))
        .map(|(v, (a, b))| v.clamp(*a, *b))
        .collect()
}

/// Minimises `f` over the box [lo, hi] (every lo < hi).
pub fn minimise<F>(f: &F, lo: &[f64], hi: &[f64], options: SearchOptions) -> Result<Minimum>
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    minimise_from(f, lo, hi, options, &[])
}

/// As [`minimise`], with warm-start points (e.g. the solutions of neighbouring
/// problems): each start refines the best of its swarm's optimum and these points.
pub fn minimise_from<F>(
    f: &F,
    lo: &[f64],
    hi: &[f64],
    options: SearchOptions,
    warm: &[Vec<f64>],
) -> Result<Minimum>
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    if lo.len() != hi.len() || lo.is_empty() || lo.iter().zip(hi).any(|(a, b)| !(a < b)) {
        return Err(Error::Numerical(
            "optimiser: empty or degenerate search box".into(),
        ));
    }
    let runs: Vec<Result<Minimum>> = (0..options.starts.max(1))
        .into_par_iter()
        .map(|start| one_start(f, lo, hi, options, start as u64, warm))
        .collect();
    let mut best: Option<Minimum> = None;
    let mut evaluations = 0;
    for r in runs {
        let m = r?;
        evaluations += m.evaluations;
        if best.as_ref().is_none_or(|b| m.cost < b.cost) {
            best = Some(m);
        }
    }
    let mut best = best.expect("at least one start");
    best.evaluations = evaluations;
    Ok(best)
}

fn one_start<F>(
    f: &F,
    lo: &[f64],
    hi: &[f64],
    options: SearchOptions,
    start: u64,
    warm: &[Vec<f64>],
) -> Result<Minimum>
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    let fail = |e: argmin::core::Error| Error::Numerical(format!("optimiser: {e}"));
    let objective = || Objective { f, lo, hi };
    // Distinct, reproducible streams per start (PCG streams are independent for
    // distinct seeds drawn from a well-mixed seed).
    let rng = rand_pcg::Pcg64Mcg::seed_from_u64(
        options
            .seed
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(start.wrapping_mul(0xD1B5_4A32_D192_ED03)),
    );
    let swarm = ParticleSwarm::new((lo.to_vec(), hi.to_vec()), options.particles.max(4))
        .with_rng_generator(rng);
    let res = Executor::new(objective(), swarm)
        .configure(|s| s.max_iters(options.iterations))
        .run()
        .map_err(fail)?;
    let swarm_evals = res.problem().counts.get("cost_count").copied().unwrap_or(0) as usize;
    let particle = res
        .state()
        .get_best_param()
        .ok_or_else(|| Error::Numerical("optimiser: swarm found no point".into()))?;
    let mut x0 = clamp(&particle.position, lo, hi);
    let mut c0 = particle.cost;
    for w in warm.iter().filter(|w| w.len() == lo.len()) {
        let w = clamp(w, lo, hi);
        let c = f(&w);
        if c < c0 {
            (x0, c0) = (w, c);
        }
    }
    // Simplex of 5 % of the box around the swarm's best, pointing inwards at the
    // bounds so that every vertex is inside.
    let mut simplex = vec![x0.clone()];
    for i in 0..x0.len() {
        let mut v = x0.clone();
        let step = 0.05 * (hi[i] - lo[i]);
        v[i] = if v[i] + step <= hi[i] {
            v[i] + step
        } else {
            v[i] - step
        };
        simplex.push(v);
    }
    let nm = NelderMead::new(simplex)
        .with_sd_tolerance(1e-12)
        .map_err(fail)?;
    let res = Executor::new(objective(), nm)
        .configure(|s| s.max_iters(options.refine_iterations))
        .run()
        .map_err(fail)?;
    let nm_evals = res.problem().counts.get("cost_count").copied().unwrap_or(0) as usize;
    let x = res
        .state()
        .get_best_param()
        .map(|p| clamp(p, lo, hi))
        .unwrap_or(x0);
    let cost = f(&x);
    Ok(Minimum {
        x,
        cost,
        evaluations: swarm_evals + nm_evals + 1 + warm.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_global_minimum_of_a_multimodal_function() {
        // Rastrigin in 3-D on [-5.12, 5.12]³: many local minima, global 0 at the origin.
        let f = |x: &[f64]| {
            x.iter()
                .map(|v| v * v - 10.0 * (2.0 * std::f64::consts::PI * v).cos() + 10.0)
                .sum::<f64>()
        };
        let lo = vec![-5.12; 3];
        let hi = vec![5.12; 3];
        let m = minimise(
            &f,
            &lo,
            &hi,
            SearchOptions {
                starts: 6,
                particles: 40,
                iterations: 80,
                refine_iterations: 300,
                seed: 3,
            },
        )
        .unwrap();
        assert!(m.cost < 1e-6, "{m:?}");
    }

    #[test]
    fn same_seed_same_bits_on_any_thread_count() {
        let f = |x: &[f64]| (x[0] - 0.3).powi(2) + (x[1] + 0.7).abs().sqrt() + (5.0 * x[0]).sin();
        let (lo, hi) = (vec![-1.0, -1.0], vec![1.0, 1.0]);
        let o = SearchOptions::default();
        let a = minimise(&f, &lo, &hi, o).unwrap();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let b = pool.install(|| minimise(&f, &lo, &hi, o).unwrap());
        assert_eq!(a.x, b.x);
        assert_eq!(a.cost.to_bits(), b.cost.to_bits());
    }

    #[test]
    fn degenerate_box_is_an_error() {
        let f = |x: &[f64]| x[0];
        assert!(minimise(&f, &[1.0], &[1.0], SearchOptions::default()).is_err());
    }
}

//! Benchmarks of issue 15: `design` with 3 classes (≤ 5 s on 2 cores, the whole
//! command's work: optimum plus the 6-point Pareto front) and `plan` (≤ 1 s: the
//! strategy's effect with its tuning uncertainty, and 20,000 Monte Carlo draws).

use corrugation::control::{spread_scaled, StationSpeeds};
use corrugation::design::{
    design, Baseline, DesignOptions, DesignProblem, Family, Limits, TractionSetup,
};
use corrugation::growth::WavelengthRange;
use corrugation::plan::{
    plan, strategy_effect, FieldRate, ModelUncertainty, PlanInputs, StrategyEffect,
};
use corrugation::site::Site;
use corrugation::units::kmh_to_ms;

fn main() {
    divan::main();
}

fn problem<'a>(
    site: &'a Site,
    raw: &'a corrugation::site::RawSpeed,
    family: Family,
) -> DesignProblem<'a> {
    let dist = site.speed().unwrap();
    DesignProblem {
        model: site.model().unwrap(),
        baseline: Baseline { dist, raw },
        range: WavelengthRange::default(),
        family,
        driver_sd: dist.sd(),
        limits: Limits {
            journey_time_budget: Some(2.0),
            ..Limits::around(dist)
        },
        traction: TractionSetup {
            station: StationSpeeds {
                stopping_fraction: 0.5,
                stopping_speed: 0.0,
                express_speed: kmh_to_ms(60.0),
                sd: dist.sd(),
            },
            approach_distance: 70.0,
        },
    }
}

#[divan::bench(sample_count = 3)]
fn design_three_classes(bencher: divan::Bencher) {
    let site = Site::case_study();
    let raw = site.raw.speed.clone().unwrap();
    let p = problem(&site, &raw, Family::Classes(3));
    bencher.bench(|| design(&p, DesignOptions::default()).unwrap());
}

#[divan::bench(sample_count = 3)]
fn design_three_classes_traction_limit(bencher: divan::Bencher) {
    let site = Site::case_study();
    let raw = site.raw.speed.clone().unwrap();
    let mut p = problem(&site, &raw, Family::Classes(3));
    p.limits.max_traction_increase = Some(0.02);
    bencher.bench(|| design(&p, DesignOptions::default()).unwrap());
}

#[divan::bench(sample_count = 10)]
fn plan_with_strategy(bencher: divan::Bencher) {
    let site = Site::case_study();
    let (model, dist) = (site.model().unwrap(), site.speed().unwrap());
    let ctrl = spread_scaled(dist, 2.0).unwrap();
    bencher.bench(|| {
        let unc = ModelUncertainty::uniform(0.1);
        let s = strategy_effect(
            "sd x2",
            model,
            dist,
            &ctrl,
            WavelengthRange::default(),
            &unc,
        )
        .unwrap();
        plan(&PlanInputs {
            field: FieldRate::from_ci95(8.77e-6, 7.0e-6, 1.05e-5).unwrap(),
            strategies: vec![StrategyEffect::measured(), s],
            initial_amplitude: 5e-6,
            limit_amplitude: 100e-6,
            passes_per_year: 353_000.0,
            cost_per_grind: 1.0,
            horizon_years: 10.0,
            samples: 20_000,
            seed: 1,
            band_points: 400,
        })
        .unwrap()
    });
}

//! Runs of whole networks: cancellation and resumption, batches merged.

use super::*;

/// A stop flag set part-way (as Ctrl-C does) ends the run with `Cancelled`;
/// the sites finished before it are in the store, and a rerun reuses them and
/// gives the uninterrupted run's results.
#[test]
fn a_stopped_run_is_cancelled_and_resumes() {
    let dir = std::env::temp_dir().join(format!("corr-screen-stop-{}", std::process::id()));
    let g = generate::generate(generate::GeneratorSettings {
        sites: 200,
        seed: 5,
        physical_fraction: 0.0,
    })
    .unwrap();
    for (name, text) in &g.files {
        let path = dir.join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    let network = Network::from_file(&dir.join("network.csv")).unwrap();
    let strategies = strategy::parse_strategies(
        "[[strategy]]\nname = \"x2\"\nsd_scale = 2.0\n",
        &dir.join("s.toml"),
    )
    .unwrap();
    let (catalog, settings) = (Catalog::shipped(), ScreenSettings::default());
    let root = crate::io::DataRoot::unconfined();
    let inputs = ScreenInputs {
        strategies: &strategies,
        catalog: &catalog,
        settings: &settings,
        root: &root,
    };
    let cache = NodeCache::in_memory();
    let whole = screen_network(&network, &inputs, &store::NoStore, &cache, &|_| {});
    assert_eq!(whole.results.len(), 200);

    let folder = store::FolderStore::new(&dir.join("store")).unwrap();
    let stop = AtomicBool::new(false);
    let steps = std::sync::atomic::AtomicUsize::new(0);
    let stop_after_50 = |p: Progress| {
        if matches!(p, Progress::Step) && steps.fetch_add(1, Ordering::SeqCst) + 1 >= 50 {
            stop.store(true, Ordering::SeqCst);
        }
    };
    let r = screen_network_until(&network, &inputs, &folder, &cache, &stop_after_50, &stop);
    assert!(matches!(r, Err(Error::Cancelled)), "{r:?}");
    let stored = std::fs::read_dir(dir.join("store")).unwrap().count();
    // At least the 50 steps before the stop, and not all: the stop skips the rest.
    assert!((50..200).contains(&stored), "{stored} sites stored");

    let rerun = screen_network(&network, &inputs, &folder, &cache, &|_| {});
    assert_eq!(rerun.reused, stored);
    assert_eq!(rerun.results, whole.results);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Batches screened separately and merged give the whole network's report: the
/// same results bit for bit (a distributed run's correctness rests on it).
#[test]
fn merged_batches_equal_the_whole_network() {
    let dir = std::env::temp_dir().join(format!("corr-screen-merge-{}", std::process::id()));
    let g = generate::generate(generate::GeneratorSettings {
        sites: 30,
        seed: 3,
        physical_fraction: 0.1,
    })
    .unwrap();
    std::fs::create_dir_all(dir.join("sites")).unwrap();
    let mut csv = String::new();
    for (name, text) in &g.files {
        if name == "network.csv" {
            csv = text.clone();
        }
        std::fs::write(dir.join(name), text).unwrap();
    }
    // A bad row (unknown track type) and its failure's place by line.
    csv.push_str("BAD,300,50,100,1e5,50,4,no_such_track,appendix_b,\n");
    let network = Network::from_csv_str(&csv, &dir.join("network.csv")).unwrap();
    assert!(g.physical_sites > 0, "the test needs physical sites");
    let strategies = strategy::parse_strategies(
        "[[strategy]]\nname = \"x2\"\nsd_scale = 2.0\n",
        &dir.join("s.toml"),
    )
    .unwrap();
    let catalog = Catalog::shipped();
    // Coarse nodes keep the physical part to a few seconds; the identity holds
    // for any node step.
    let settings = ScreenSettings {
        node_step_kmh: 20.0,
        ..ScreenSettings::default()
    };
    let root = crate::io::DataRoot::unconfined();
    let inputs = ScreenInputs {
        strategies: &strategies,
        catalog: &catalog,
        settings: &settings,
        root: &root,
    };
    let cache = NodeCache::in_memory();
    let whole = screen_network(&network, &inputs, &store::NoStore, &cache, &|_| {});
    let batches = batches(&network, &inputs, 5);
    assert!(batches.len() > 3);
    let parts = batches
        .iter()
        .rev()
        .map(|b| {
            // The rows travel with the task, and its report back, in their
            // binary form (`screen::wire`), as in a Dask run.
            let rows = distributed::batch_rows(&network, b);
            let sites = wire::decode_rows(&wire::encode_rows(&rows).unwrap()).unwrap();
            assert_eq!(sites, rows);
            // A fresh cache per batch, as on a separate worker.
            let part = screen_sites(
                &sites,
                &inputs,
                &store::NoStore,
                &NodeCache::in_memory(),
                &|_| {},
            );
            wire::decode_report(&wire::encode_report(&part)).unwrap()
        })
        .collect();
    let merged = merge_reports(&network, parts);
    assert_eq!(merged.results, whole.results);
    assert_eq!(merged.failures, whole.failures);
    assert_eq!(merged.failures.len(), 1);
    assert_eq!(merged.computed, whole.computed);
    assert_eq!(merged.nodes_computed, whole.nodes_computed);
    assert!(sites_by_id(&network, &["nope".to_string()]).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A physical site named by a site file (one without a `[model]`) is planned into
/// a chunk, not by configuration (planning reads no site file): two such rows of
/// one configuration in two batches give the whole network's results bit for bit,
/// each batch computing the configuration's nodes (twice the whole run's nodes).
#[test]
fn physical_rows_with_site_files_in_chunks_equal_the_whole_network() {
    let dir = std::env::temp_dir().join(format!("corr-screen-chunks-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let site = "[speed]\ndistribution = \"normal\"\nmean_kmh = 54\nsd_kmh = 4\n";
    std::fs::write(dir.join("speed_only.toml"), site).unwrap();
    let mut csv = String::from(
        "site_id,radius_m,cant_mm,length_m,wheelset_passes_per_year,mean_kmh,sd_kmh,track_type,vehicle_type,site_file\n",
    );
    for id in ["A", "B"] {
        csv.push_str(&format!(
            "{id},300,60,100,1e5,50,4,appendix_b,appendix_b,speed_only.toml\n"
        ));
    }
    let network = Network::from_csv_str(&csv, &dir.join("network.csv")).unwrap();
    let strategies = [strategy::Strategy::baseline()];
    let catalog = Catalog::shipped();
    // Coarse nodes keep it to seconds; the identity holds for any node step.
    let settings = ScreenSettings {
        node_step_kmh: 20.0,
        ..ScreenSettings::default()
    };
    let root = crate::io::DataRoot::unconfined();
    let inputs = ScreenInputs {
        strategies: &strategies,
        catalog: &catalog,
        settings: &settings,
        root: &root,
    };
    let whole = screen_network(
        &network,
        &inputs,
        &store::NoStore,
        &NodeCache::in_memory(),
        &|_| {},
    );
    assert_eq!(whole.results.len(), 2);
    assert!(whole.results.iter().all(|r| r.model == ModelKind::Physical));
    let plan = batches(&network, &inputs, 1);
    assert_eq!(plan, vec![vec![0], vec![1]]);
    let parts = plan
        .iter()
        .map(|b| {
            let rows = distributed::batch_rows(&network, b);
            screen_sites(
                &rows,
                &inputs,
                &store::NoStore,
                &NodeCache::in_memory(),
                &|_| {},
            )
        })
        .collect();
    let merged = merge_reports(&network, parts);
    assert_eq!(merged.results, whole.results);
    assert_eq!(merged.failures, whole.failures);
    assert_eq!(merged.nodes_computed, 2 * whole.nodes_computed);
    std::fs::remove_dir_all(&dir).unwrap();
}

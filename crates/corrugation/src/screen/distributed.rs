//! A network screened in batches on other processes or machines (Dask): the client
//! reads and validates the network once and plans batches ([`batches`]); each task
//! carries its batch's rows ([`NetworkSite`] is serialisable), so a worker reads
//! only the files those rows name; the client merges the batch reports into the
//! whole network's ([`merge_reports`]), bit for bit what one process gives.

use super::network::{Network, NetworkSite};
use super::{ScreenInputs, ScreenReport, SiteFailure};
use crate::error::{Error, Result};
use rayon::prelude::*;
use std::collections::HashMap;

/// Batches of a network for distributed runs: the rows without a site file (sites
/// screened physically from their curve and types) stay together by physical
/// configuration (their speed nodes are computed once), the rows with a site file
/// go in chunks of `analytic_chunk`. Indices into `network.sites`, in order.
///
/// Planning reads no site file (the task that screens a row reads it, once): a
/// site file without a `[model]` makes its row a physical site that its chunk's
/// task screens, with the chunk's other sites of its configuration (and, with a
/// shared node cache, the nodes other tasks computed). The results never depend on
/// the batches. Linear in the sites (configurations found by hash).
pub fn batches(network: &Network, inputs: &ScreenInputs, analytic_chunk: usize) -> Vec<Vec<usize>> {
    let keys: Vec<Option<String>> = network
        .sites
        .par_iter()
        .map(|row| physical_key(row, inputs))
        .collect();
    let mut by_key: Vec<Vec<usize>> = Vec::new();
    let mut group_of: HashMap<String, usize> = HashMap::new();
    let mut analytic = Vec::new();
    for (i, key) in keys.into_iter().enumerate() {
        match key {
            Some(k) => {
                let g = *group_of.entry(k).or_insert_with(|| {
                    by_key.push(Vec::new());
                    by_key.len() - 1
                });
                by_key[g].push(i);
            }
            None => analytic.push(i),
        }
    }
    let mut out: Vec<Vec<usize>> = analytic
        .chunks(analytic_chunk.max(1))
        .map(<[usize]>::to_vec)
        .collect();
    out.extend(by_key);
    out
}

/// The physical configuration key of a row without a site file (rows that fail
/// to build a model count as analytic here: they fail fast in any batch).
fn physical_key(row: &NetworkSite, inputs: &ScreenInputs) -> Option<String> {
    super::prepare::row_physical_key(row, inputs).ok().flatten()
}

/// The sites of `network` at `indices` (a batch of [`batches`]), to send with a task.
pub fn batch_rows(network: &Network, indices: &[usize]) -> Vec<NetworkSite> {
    indices
        .iter()
        .filter_map(|&i| network.sites.get(i).cloned())
        .collect()
}

/// The sites of `network` named by `ids`, in the order of `ids` (a distributed run's
/// batch, sent as site ids). An id the network does not have is an error.
pub fn sites_by_id(network: &Network, ids: &[String]) -> Result<Vec<NetworkSite>> {
    let index: HashMap<&str, &NetworkSite> = network
        .sites
        .iter()
        .map(|s| (s.site_id.as_str(), s))
        .collect();
    ids.iter()
        .map(|id| {
            index.get(id.as_str()).map(|s| (*s).clone()).ok_or_else(|| {
                Error::param(
                    "site_id",
                    format!("{id:?} is not a site of {}", network.source.display()),
                )
            })
        })
        .collect()
}

/// The reports of batches of `network` (from [`batches`], screened with
/// [`screen_sites`]) merged into the report [`screen_network`] gives for the whole
/// network: results in network order, the network's bad rows with the batches'
/// failures ordered by line, the counts summed.
pub fn merge_reports(network: &Network, parts: Vec<ScreenReport>) -> ScreenReport {
    let order: HashMap<&str, usize> = network
        .sites
        .iter()
        .enumerate()
        .map(|(i, s)| (s.site_id.as_str(), i))
        .collect();
    let mut merged = ScreenReport {
        results: Vec::new(),
        failures: network
            .bad_rows
            .iter()
            .map(|b| SiteFailure {
                site_id: b.site_id.clone(),
                line: b.line,
                message: b.message.clone(),
            })
            .collect(),
        computed: 0,
        reused: 0,
        nodes_computed: 0,
        notes: Vec::new(),
    };
    for p in parts {
        merged.results.extend(p.results);
        merged.failures.extend(p.failures);
        merged.computed += p.computed;
        merged.reused += p.reused;
        merged.nodes_computed += p.nodes_computed;
        for n in p.notes {
            if !merged.notes.contains(&n) {
                merged.notes.push(n);
            }
        }
    }
    merged
        .results
        .sort_by_key(|r| order.get(r.site_id.as_str()).copied().unwrap_or(usize::MAX));
    merged.failures.sort_by_key(|f| f.line);
    merged
}

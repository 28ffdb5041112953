//! Writes the corridor-dense zone set of `benches/gfs.rs` (10 000 small polygons over the
//! standard members' corridor west of DC) as a GeoJSON zone file, for the end-to-end figure in
//! `benches/README.md`:
//!
//! ```text
//! cargo run --release --example corridor_zones -- /tmp/corridor.geojson [COUNT]
//! habrisk assess standard.toml --zones /tmp/corridor.geojson --threads 1 …
//! ```

#[path = "../benches/support/corridor.rs"]
mod corridor;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let out = args
        .next()
        .ok_or("usage: corridor_zones OUT.geojson [COUNT]")?;
    let n: usize = match args.next() {
        Some(s) => s.parse().map_err(|e| format!("COUNT {s:?}: {e}"))?,
        None => 10_000,
    };
    std::fs::write(&out, corridor::corridor_geojson(n)).map_err(|e| format!("{out}: {e}"))?;
    eprintln!("wrote {n} zones to {out}");
    Ok(())
}

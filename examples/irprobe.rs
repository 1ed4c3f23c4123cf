use hybridnav::Config;
use hybridnav::experiments::bench::fixtures::{record_episode, replay_shared};
use hybridnav::experiments::bench::world_batch::{replay_alone, run_maps_alone, run_maps_shared, sparse_maps};
fn main() {
    let mut config = Config::default();
    if let Ok(path) = std::env::var("PROBE_CONFIG") {
        config = Config::load_over(std::path::Path::new(&path), &Config::default()).expect("config");
    }
    let what = std::env::args().nth(1).unwrap();
    let n: usize = std::env::args().nth(2).map_or(50, |a| a.parse().unwrap());
    let maps = sparse_maps(n, &config);
    let steps = match what.as_str() {
        "shared" => run_maps_shared(&maps, &config, 16).0,
        "alone" => run_maps_alone(&maps, &config),
        f => {
            let eps: Vec<_> = maps.iter().map(|m| record_episode(m, &config)).collect();
            if f == "floor_shared" { replay_shared(&eps, &config, 16) } else { replay_alone(&eps, &config) }
        }
    };
    println!("{what} {steps}");
}

use hybridnav::Config;
use hybridnav::experiments::bench::world_batch::world_batch_bench;
fn main() {
    let config = Config::default();
    for k in std::env::args().skip(1).map(|a| a.parse::<usize>().unwrap()) {
        let b = world_batch_bench(&config, 100, k, 5);
        println!("K={k:3} alone {:.1} eps/s  batched {:.1} eps/s  speedup {:.2}  share alone {:.3} batched {:.3}  floor {:.0}/{:.0} steps/s",
            b.alone_episodes_per_s, b.batched_episodes_per_s, b.speedup, b.alone_over_floor, b.batched_over_floor, b.floor_alone_steps_per_s, b.floor_batched_steps_per_s);
    }
}

use hybridnav::Config;
use hybridnav::bench::*;
use hybridnav::plant::{Plant, RapierPlant};
use hybridnav::robot::WheelSpeeds;
fn main() {
    let config = Config::default();
    let map = scene(30, 1);
    let n: usize = std::env::args().nth(2).unwrap().parse().unwrap();
    let mut plant = RapierPlant::new(&config, map.start, &map.obstacles);
    let straight = WheelSpeeds { right: 0.0707, left: 0.0707 };
    let mode = std::env::args().nth(1).unwrap_or_default();
    let ns = if mode == "bare" {
        let mut b = BareWorld::new(&map, &config);
        time_ns(9, n, |_| b.step())
    } else {
        time_ns(9, n, |_| plant.step(straight))
    };
    println!("{mode} {n} {ns:.0} ns");
}

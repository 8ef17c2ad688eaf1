use hgsim::kernel::NullSink;
use hgsim::model::{Point, Start};
use hgsim::world::testing;
fn main() {
    let mut rows = vec![vec!['.'; 100]; 100];
    // a few walls
    for y in 0..80 {
        rows[y][30] = '@';
        rows[y][31] = '@';
    }
    for y in 20..100 {
        rows[y][65] = '@';
    }
    for x in 40..60 {
        rows[50][x] = '@';
    }
    for i in 0..300u32 {
        let x = (i * 37 % 97) as usize;
        let y = (i * 53 % 89) as usize;
        rows[y][x] = '@';
    }
    let rows: Vec<String> = rows.into_iter().map(|r| r.into_iter().collect()).collect();
    let rows: Vec<&str> = rows.iter().map(|s| s.as_str()).collect();
    let mut s = testing::scenario(
        testing::grid(&rows),
        &[Point::new(0, 0)],
        &[Point::new(0, 0)],
        25,
        1000.0,
    );
    s.hunters.as_mut().unwrap().count = 4;
    s.hunters.as_mut().unwrap().start = Start::Border;
    s.gatherers.as_mut().unwrap().count = 2;
    s.gatherers.as_mut().unwrap().start = Start::Border;
    s.knowledge.decay = Some(500.0);
    let n: u32 = std::env::args().nth(1).map_or(10, |a| a.parse().unwrap());
    let t0 = std::time::Instant::now();
    let mut events = 0;
    let mut gathered = 0;
    for run in 0..n {
        let strategies = hgsim::strategy::for_agents(&s).unwrap();
        let mut m = hgsim::world::Mission::new(&s, run, strategies);
        m.set_bit_parallel(std::env::var("SLOW").is_err());
        let out = m.run(&mut NullSink);
        events += out.events;
        gathered += out.tasks_gathered;
        if run == 0 {
            println!(
                "eta {:?} cost {} gathered {} events {}",
                out.eta_total, out.cost_total, out.tasks_gathered, out.events
            );
        }
    }
    let el = t0.elapsed();
    println!(
        "{n} runs: {:.1} ms/run, {} events/run, {:.0} events/s, {} gathered/run",
        el.as_secs_f64() * 1000.0 / n as f64,
        events / n as u64,
        events as f64 / el.as_secs_f64(),
        gathered / n
    );
}

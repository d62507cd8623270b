//! Benchmark of the CDR encoding and decoding of one step's four messages at the default
//! scenario's sizes, as the recorder node and `simulate --out` encode every step and the
//! readers decode them. Prints nanoseconds per step, in three rounds.

use std::hint::black_box;
use std::time::Instant;

use lashsim_messages::*;

fn main() {
    let built = lashsim_scenario::Scenario::paper().build("paper").expect("the paper scenario builds");
    let mut sim = lashsim_model::Simulator::new(built.model.clone());
    let mut out = lashsim_model::Outputs::new(&built.model);
    let ship = lashsim_seakeeping::ShipMotion::still(0.0);
    sim.outputs(&ship, &mut out);
    let (a, b, c, d) = (
        ShipMotionMsg::new(1, &ship),
        TrailerStateMsg::new(1, sim.state()),
        LashingsMsg::new(1, &out),
        SupportsMsg::new(1, &out),
    );
    let encoded = [a.to_cdr(), b.to_cdr(), c.to_cdr(), d.to_cdr()];
    let size: usize = encoded.iter().map(Vec::len).sum();
    let mut w = CdrWriter::new();
    const N: u32 = 200_000;
    for round in 0..3 {
        let t = Instant::now();
        for _ in 0..N {
            w.clear();
            black_box(&a).write_cdr(&mut w);
            black_box(w.as_bytes());
            w.clear();
            black_box(&b).write_cdr(&mut w);
            black_box(w.as_bytes());
            w.clear();
            black_box(&c).write_cdr(&mut w);
            black_box(w.as_bytes());
            w.clear();
            black_box(&d).write_cdr(&mut w);
            black_box(w.as_bytes());
        }
        let enc = t.elapsed().as_secs_f64() * 1e9 / N as f64;
        let t = Instant::now();
        for _ in 0..N {
            black_box(ShipMotionMsg::read_cdr(black_box(&encoded[0])).unwrap());
            black_box(TrailerStateMsg::read_cdr(black_box(&encoded[1])).unwrap());
            black_box(LashingsMsg::read_cdr(black_box(&encoded[2])).unwrap());
            black_box(SupportsMsg::read_cdr(black_box(&encoded[3])).unwrap());
        }
        let dec = t.elapsed().as_secs_f64() * 1e9 / N as f64;
        println!("cdr round {round}: encode {enc:.0} ns, decode {dec:.0} ns per step of four messages ({size} bytes)");
    }
}

use lashsim_scenario::{PAPER_SCENARIO, Scenario};
fn run(o: &[String]) -> (Vec<f64>, usize, f64) {
    let mut o = o.to_vec();
    o.extend(std::env::args().skip(1));
    o.push("solver.substeps=2000".into());
    o.push("solver.duration_s=30".into());
    let b = Scenario::parse(PAPER_SCENARIO, "p", &o).unwrap().build("p").unwrap();
    let need = ((0.01 / (0.85 * b.stability.max_step)).ceil() as usize)
        .max(std::env::var("MINSUB").ok().and_then(|x| x.parse().ok()).unwrap_or(2));
    o.pop();
    o.pop();
    o.push(format!("solver.substeps={need}"));
    o.push("solver.duration_s=30".into());
    let b = Scenario::parse(PAPER_SCENARIO, "p", &o).unwrap().build("p").unwrap();
    let mut peaks = vec![0.0f64; 8];
    let t0 = std::time::Instant::now();
    lashsim::run::run(&b, b.steps, |_, _, _, out| {
        for (p, l) in peaks.iter_mut().zip(&out.lashings) {
            *p = p.max(l.tension)
        }
    })
    .unwrap();
    (peaks, need, t0.elapsed().as_secs_f64())
}
fn main() {
    let (rigid, _, _) = run(&[]);
    println!("rigid {:?}", rigid.iter().map(|x| (x / 1e3 * 100.0).round() / 100.0).collect::<Vec<_>>());
    for ei in [200.0, 2000.0, 20000.0, 200000.0] {
        for ea in [ei] {
            let o = vec![
                "trailer.chassis=flexible".to_string(),
                format!("trailer.spine.bending_stiffness_mn_m2={ei}"),
                format!("trailer.spine.axial_stiffness_mn={ea}"),
            ];
            let (f, need, wall) = run(&o);
            let dev = f.iter().zip(&rigid).map(|(a, b)| ((a - b) / b).abs()).fold(0.0, f64::max);
            println!(
                "EI {ei} EA {ea}: substeps {need} wall {wall:.2}s maxdev {:.4} {:?}",
                dev,
                f.iter().map(|x| (x / 1e3 * 100.0).round() / 100.0).collect::<Vec<_>>()
            );
        }
    }
}

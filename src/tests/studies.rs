//! The paper's section 6 on reduced grids, in process (the fast tier): each study's sweep file
//! of `sweeps/` with its grid cut to the points that show the finding's shape, run case by case
//! through [`crate::sweep::run_case`] as `lashsim sweep` runs them. What each finding is, and
//! why, is written out beside the whole study's test in `tests/e2e/sweep.rs`; the paper states
//! the findings (its Figures 20-22), and these tests hold the same shape on fewer points.

use std::path::Path;

use crate::sweep::{CaseResult, Sweep, run_case};

/// The repository's sweep file `name` with `from` replaced by `to` (its grid, reduced), run.
fn study(name: &str, from: &str, to: &str) -> Vec<CaseResult> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps").join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains(from), "{name} no longer has `{from}`: update the reduced grid");
    let sweep = Sweep::parse(&text.replace(from, to), &path, usize::MAX).unwrap();
    sweep.cases.iter().map(|c| run_case(&sweep, c, None).unwrap().0).collect()
}

fn label<'a>(r: &'a CaseResult, axis: &str) -> &'a str {
    &r.case.axes.iter().find(|a| a.axis == axis).unwrap().label
}

fn number(r: &CaseResult, axis_end: &str) -> f64 {
    r.case.axes.iter().find(|a| a.axis.ends_with(axis_end)).unwrap().number.unwrap()
}

fn peak(r: &CaseResult, id: &str) -> f64 {
    r.lashings.iter().find(|l| l.id == id).unwrap().peak_kn
}

fn mean(r: &CaseResult, id: &str) -> f64 {
    r.lashings.iter().find(|l| l.id == id).unwrap().mean_kn
}

fn largest(r: &CaseResult) -> f64 {
    r.lashings.iter().map(|l| l.peak_kn).fold(0.0, f64::max)
}

/// Finding 1 (Figure 20): in beam seas R1 grows with the wave period up to the roll resonance,
/// 10 s, and falls after it; here on 7, 9, 10, 11 and 13 s, in both readings (roll and pitch
/// alone, the paper's; all six motions, lashsim's default).
#[test]
fn study_b_on_five_periods_peaks_at_the_roll_resonance() {
    let rows = study(
        "beam-period.toml",
        "range = { from = 6.0, to = 16.0, step = 0.5 }",
        "values = [7.0, 9.0, 10.0, 11.0, 13.0]",
    );
    assert_eq!(rows.len(), 10);
    for drive in ["roll+pitch", "all"] {
        let r1: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| label(r, "drive") == drive)
            .map(|r| (number(r, "period_s"), peak(r, "R1")))
            .collect();
        let at = r1.iter().copied().fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a }).0;
        assert_eq!(at, 10.0, "{drive}: R1 peaks at {at} s: {r1:?}");
        for w in r1.windows(2) {
            let ((t0, p0), (t1, p1)) = (w[0], w[1]);
            if t1 <= 10.0 {
                assert!(p1 > p0, "{drive}: R1 grows towards resonance: {r1:?}");
            } else if t0 >= 10.0 {
                assert!(p1 < p0, "{drive}: R1 falls after resonance: {r1:?}");
            }
        }
    }
}

/// Finding 2: beam seas give the largest lashing loads, at 24 kn and at 0 kn, in both
/// readings; here on the headings 45, 90 and 135°.
#[test]
fn study_a_on_three_headings_is_largest_in_beam_seas() {
    let rows =
        study("heading.toml", "values = [10.0, 45.0, 60.0, 90.0, 120.0, 135.0, 170.0]", "values = [45.0, 90.0, 135.0]");
    assert_eq!(rows.len(), 12);
    for drive in ["roll+pitch", "all"] {
        for speed in [0.0, 24.0] {
            let cases: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| label(r, "drive") == drive && number(r, "speed_kn") == speed)
                .map(|r| (number(r, "heading_deg"), largest(r)))
                .collect();
            let at = cases.iter().copied().fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a }).0;
            assert_eq!(at, 90.0, "{drive}, {speed} kn: {cases:?}");
        }
    }
}

/// Finding 3 (Figure 22): the mean load of lashing 4 grows from position 1 to 4 (away from the
/// centres of roll and pitch), on the left and for left and right together; here on positions
/// 1, 2 and 4 (position 3 cut), in both readings. And finding 5 on each of them.
#[test]
fn study_c_on_three_positions_grows_away_from_the_centres_of_motion() {
    let three = r#"  { label = "3", set = { "placement.x_over_l" = 0.902504, "placement.y_from_centreline_m" = 8.5, "placement.deck" = "main" } },
"#;
    let rows = study("positions.toml", three, "");
    assert_eq!(rows.len(), 6);
    for drive in ["roll+pitch", "all"] {
        let cases: Vec<&CaseResult> = rows.iter().filter(|r| label(r, "drive") == drive).collect();
        let l4: Vec<f64> = cases.iter().map(|r| mean(r, "L4")).collect();
        let both: Vec<f64> = cases.iter().map(|r| mean(r, "L4") + mean(r, "R4")).collect();
        assert!(l4.windows(2).all(|w| w[1] > w[0]), "{drive}: L4 mean {l4:?}");
        assert!(both.windows(2).all(|w| w[1] > w[0]), "{drive}: L4+R4 mean {both:?}");
        // Finding 5: the lashings of one side do not share the load equally (the prescriptive
        // check assumes they do): the largest peak of a side is over 1.5 times its smallest.
        for r in &cases {
            for side in ["L", "R"] {
                let p: Vec<f64> = (1..=4).map(|i| peak(r, &format!("{side}{i}"))).collect();
                let (lo, hi) = (p.iter().copied().fold(f64::MAX, f64::min), p.iter().copied().fold(0.0, f64::max));
                assert!(hi > 1.5 * lo, "{drive}: {side} lashings {p:?}");
            }
        }
    }
}

use shellindent_theory::stability;
use std::time::Instant;
fn main() {
    let args: Vec<f64> = std::env::args().skip(1).map(|s| s.parse().unwrap()).collect();
    let mut prev: Option<stability::StabilityOnset> = None;
    for &tau in &args {
        let t = Instant::now();
        match stability::onset_from(tau, prev.as_ref()) {
            Ok(o) => {
                println!("tau {tau}: delta_c {:.10} m_c {} m_cont {:.4} d_cont {:.10} hoop {:.10} solves {} ({:.3}s)", o.delta_c, o.m_c, o.m_c_continuous, o.delta_c_continuous, o.hoop_onset, o.dense_solves, t.elapsed().as_secs_f64());
                for (m, d) in &o.neutral { println!("  m {m:.4} delta_n {d:.10}"); }
                prev = Some(o);
            }
            Err(e) => println!("tau {tau}: {e} ({:.3}s)", t.elapsed().as_secs_f64()),
        }
    }
}

//! Run the embedding example and print what it read from its own stepping loop.

fn main() -> std::process::ExitCode {
    let speed = std::env::args()
        .nth(1)
        .map(|s| s.parse::<f64>())
        .unwrap_or(Ok(80.0));
    let Ok(speed) = speed else {
        eprintln!("usage: embed [SPEED_KMH]");
        return std::process::ExitCode::from(2);
    };
    let run = || -> Result<embed::Summary, Box<dyn std::error::Error>> {
        let sys = embed::system(speed)?;
        embed::simulate(&sys, |_| {})
    };
    match run() {
        Ok(s) => {
            println!("speed_kmh {speed}, dt {:.3e} s, {} steps", s.dt, s.steps);
            for (k, d) in s.daf().iter().enumerate() {
                println!(
                    "span {}: max moment {:.1} kN m, static {:.1} kN m, DAF {:.4}",
                    k + 1,
                    s.max_moment_nm[k] / 1e3,
                    s.static_moment_nm[k] / 1e3,
                    d
                );
            }
            for (i, f) in s.max_tyre_force_n.iter().enumerate() {
                println!("tyre {}: max force {:.1} kN", i + 1, f / 1e3);
            }
            println!("max body bounce {:.3} mm", s.max_bounce_m * 1e3);
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::from(3)
        }
    }
}

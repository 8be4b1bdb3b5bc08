//! A small HTTP load generator for `scripts/bench-load.sh`: `C` connections issue GET requests to one URL
//! for `D` seconds; prints throughput and latency percentiles. With `--upload FILE` it instead times one
//! POST of the file (ingest rate).
//!
//! `cargo run --release --example loadgen -- URL KEY [--connections 64] [--seconds 10] [--upload FILE --content-type text/csv]`

use std::time::{Duration, Instant};

fn arg(args: &[String], name: &str) -> Option<String> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .cloned()
}

fn percentile(sorted: &[Duration], p: f64) -> Duration {
    if sorted.is_empty() {
        return Duration::ZERO;
    }
    let i = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

#[tokio::main]
async fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (Some(url), Some(key)) = (args.get(1).cloned(), args.get(2).cloned()) else {
        eprintln!(
            "usage: loadgen URL KEY [--connections N] [--seconds S] [--upload FILE --content-type T]"
        );
        std::process::exit(2);
    };
    let client = reqwest::Client::builder()
        .pool_max_idle_per_host(1024)
        .build()?;
    if let Some(file) = arg(&args, "--upload") {
        let body = std::fs::read(&file)?;
        let len = body.len();
        let content_type = arg(&args, "--content-type").unwrap_or_else(|| "text/csv".into());
        let started = Instant::now();
        let r = client
            .post(&url)
            .bearer_auth(&key)
            .header("content-type", content_type)
            .body(body)
            .send()
            .await?;
        let status = r.status();
        let text = r.text().await?;
        let s = started.elapsed().as_secs_f64();
        println!(
            "upload {len} bytes: HTTP {status} in {s:.3} s = {:.1} MB/s",
            len as f64 / 1e6 / s
        );
        if !status.is_success() {
            eprintln!("{text}");
        }
        return Ok(());
    }
    let connections: usize = arg(&args, "--connections")
        .and_then(|v| v.parse().ok())
        .unwrap_or(64);
    let seconds: u64 = arg(&args, "--seconds")
        .and_then(|v| v.parse().ok())
        .unwrap_or(10);
    let deadline = Instant::now() + Duration::from_secs(seconds);
    let started = Instant::now();
    let tasks: Vec<_> = (0..connections)
        .map(|_| {
            let (client, url, key) = (client.clone(), url.clone(), key.clone());
            tokio::spawn(async move {
                let mut latencies = Vec::new();
                let mut errors = 0u64;
                while Instant::now() < deadline {
                    let t = Instant::now();
                    match client.get(&url).bearer_auth(&key).send().await {
                        Ok(r) if r.status().is_success() => {
                            let _ = r.bytes().await;
                            latencies.push(t.elapsed());
                        }
                        _ => errors += 1,
                    }
                }
                (latencies, errors)
            })
        })
        .collect();
    let mut all = Vec::new();
    let mut errors = 0;
    for t in tasks {
        let (l, e) = t.await?;
        all.extend(l);
        errors += e;
    }
    let elapsed = started.elapsed().as_secs_f64();
    all.sort();
    println!(
        "{} requests in {elapsed:.1} s with {connections} connections: {:.0} req/s, errors {errors}",
        all.len(),
        all.len() as f64 / elapsed
    );
    println!(
        "latency p50 {:.2} ms, p90 {:.2} ms, p99 {:.2} ms, max {:.2} ms",
        percentile(&all, 0.50).as_secs_f64() * 1e3,
        percentile(&all, 0.90).as_secs_f64() * 1e3,
        percentile(&all, 0.99).as_secs_f64() * 1e3,
        all.last().copied().unwrap_or_default().as_secs_f64() * 1e3
    );
    Ok(())
}

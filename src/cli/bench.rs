//! `whereto bench`.

use anyhow::Result;
use clap::Args;

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Smaller budgets (a smoke run, ~1 minute).
    #[arg(long)]
    pub quick: bool,
    /// MCTS seeds per reference-scene profile.
    #[arg(long, default_value_t = 10)]
    pub seeds: u64,
    /// Only the synthetic row of N objects (M = N/5; no reference rows).
    #[arg(long, value_name = "N", conflicts_with = "home")]
    pub only: Option<usize>,
    /// Only the whole home given as names (1,000 things in 40 receptacles; no other rows).
    #[arg(long)]
    pub home: bool,
    /// Print the table as JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &BenchArgs) -> Result<()> {
    let seeds = args.seeds.max(1);
    let v = whereto::bench::run(whereto::bench::BenchOptions {
        quick: args.quick,
        seeds,
        only: args.only,
        home: args.home,
    });
    if args.json {
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        print!("{}", whereto::bench::render(&v));
    }
    Ok(())
}

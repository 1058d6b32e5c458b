//! `whereto scene list | show | new | synthetic`.

use super::common::open_store;
use anyhow::Result;
use clap::{Args, Subcommand};
use std::path::Path;
use std::sync::Arc;
use whereto::profile::Preferences;
use whereto::situation::Situation;

#[derive(Args, Debug)]
pub struct SceneArgs {
    #[command(subcommand)]
    pub command: SceneCommand,
}

#[derive(Subcommand, Debug)]
pub enum SceneCommand {
    /// The reference scenes shipped with whereto.
    List,
    /// Write a seeded synthetic scene file (for benchmarks and experiments) to stdout.
    Synthetic {
        #[arg(long, default_value_t = 20)]
        objects: usize,
        #[arg(long, default_value_t = 10)]
        receptacles: usize,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Fraction of objects (0–1) bigger than a cell, which need a block of two cells.
        #[arg(long, default_value_t = 0.0)]
        big: f64,
    },
    /// Write a room given as names (a names-only scene file) from a few typed lines or
    /// from --name, --receptacles and --objects.
    New(super::scene_new::NewArgs),
    /// The scene as the planner uses it, every prior included.
    Show {
        /// A reference scene id or the path of a scene file.
        scene: String,
        /// Show usage as adjusted for this person.
        #[arg(long)]
        user: Option<String>,
        #[arg(long)]
        json: bool,
    },
}

pub fn run(args: &SceneArgs, db: &Path) -> Result<()> {
    match &args.command {
        SceneCommand::List => {
            for (id, _) in whereto::scene::REFERENCE_SCENES {
                let s = whereto::scenes::load_scene(id)?;
                println!(
                    "{id:<12} {} objects, {} receptacles, {} slots — {}",
                    s.n_objects(),
                    s.n_receptacles(),
                    s.slots.len(),
                    s.name
                );
            }
            Ok(())
        }
        SceneCommand::Synthetic {
            objects,
            receptacles,
            seed,
            big,
        } => {
            if !(1..=whereto::scene::MAX_OBJECTS).contains(objects)
                || !(1..=whereto::scene::MAX_RECEPTACLES).contains(receptacles)
            {
                anyhow::bail!(
                    "--objects must be 1..={} and --receptacles 1..={}",
                    whereto::scene::MAX_OBJECTS,
                    whereto::scene::MAX_RECEPTACLES
                );
            }
            if !(0.0..=1.0).contains(big) {
                anyhow::bail!("--big must be a fraction in 0..=1");
            }
            let file =
                whereto::scene::synthetic::synthetic_with(*objects, *receptacles, *seed, *big);
            // Validate before printing: what we write always loads.
            whereto::scene::from_scene_file(file.clone(), "synthetic")?;
            println!("{}", serde_json::to_string_pretty(&file)?);
            Ok(())
        }
        SceneCommand::New(a) => super::scene_new::run(a),
        SceneCommand::Show { scene, user, json } => {
            let mut scene = whereto::scenes::load_scene(scene)?;
            if let Some(u) = user {
                let store = open_store(db)?;
                let state = store.state(u, Some(&scene.id))?;
                // A usage of the person's replaces the derived one: say so beside it.
                if let Some(objects) = scene
                    .provenance
                    .get_mut("values")
                    .and_then(|v| v.get_mut("objects"))
                {
                    for id in state.facts.usage.keys() {
                        if let Some(p) = objects.get_mut(id.as_str()) {
                            p["usage"] = serde_json::json!(format!("the person's ({u})"));
                        }
                    }
                }
                let preferences = Preferences {
                    weights: whereto::constructs::Weights::uniform(),
                    facts: state.facts,
                };
                let (situation, notices) = Situation::new(Arc::new(scene), preferences)?;
                for n in &notices {
                    eprintln!("note: {}", whereto::text::sanitize(n));
                }
                scene = situation.scene().clone();
            }
            if *json {
                println!(
                    "{}",
                    whereto::output::json_pretty(&whereto::report::scene_json(&scene))
                );
            } else {
                print_scene(&scene);
            }
            Ok(())
        }
    }
}

fn print_scene(scene: &whereto::scene::Scene) {
    let clean = whereto::text::sanitize;
    println!(
        "{} ({}) — {}",
        clean(&scene.name),
        scene.id,
        clean(&scene.source)
    );
    if let Some(d) = &scene.description {
        println!("{}", clean(d));
    }
    println!("\nobjects (usage per week, spatial prior):");
    for o in &scene.objects {
        let prior = match &o.spatial_prior {
            Some(p) => format!("({:.2}, {:.2}, {:.2})", p.x, p.y, p.z),
            None => "none".into(),
        };
        println!(
            "  {:<24} {:>5.2}/wk  v* = {prior}{}",
            o.id,
            o.usage,
            o.spatial_anchor
                .as_ref()
                .map(|a| format!("  [{}]", clean(a)))
                .unwrap_or_default()
        );
    }
    println!("\nreceptacles (accessibility, slots):");
    for (j, r) in scene.receptacles.iter().enumerate() {
        let slots = scene.slots.iter().filter(|s| s.receptacle == j).count();
        println!("  {:<24} α = {:.3}  {} slots", r.id, r.accessibility, slots);
    }
    print_affinities(scene);
    println!("\ncommonsense (best receptacle per object):");
    for (i, o) in scene.objects.iter().enumerate() {
        let (best, score) = (0..scene.n_receptacles())
            .map(|j| (j, scene.commonsense_score(i, j)))
            .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
        println!(
            "  {:<24} {} ({:.2})",
            o.id, scene.receptacles[best].id, score
        );
    }
}

/// The strongest affinities, with where each came from.
fn print_affinities(scene: &whereto::scene::Scene) {
    const SHOWN: usize = 12;
    let mut pairs: Vec<(usize, usize, f64)> = scene.affinity.pairs().collect();
    if pairs.is_empty() {
        return;
    }
    pairs.sort_by(|a, b| {
        b.2.abs()
            .total_cmp(&a.2.abs())
            .then((a.0, a.1).cmp(&(b.0, b.1)))
    });
    println!("\naffinities (σ, strongest first):");
    for &(i, j, v) in pairs.iter().take(SHOWN) {
        let pair = format!("{} ~ {}", scene.objects[i].id, scene.objects[j].id);
        match scene.affinity_reasons.get(&(i, j)) {
            Some(why) => println!(
                "  {pair:<40} {v:+.2}  {}",
                whereto::text::sanitize_line(why)
            ),
            None => println!("  {pair:<40} {v:+.2}"),
        }
    }
    if pairs.len() > SHOWN {
        println!(
            "  … and {} more (`scene show --json` lists them all)",
            pairs.len() - SHOWN
        );
    }
}

//! Sorting by colour: when the person's examples are explained better by how light or
//! dark things are (or by their colour) than by what they are, the objects not shown
//! follow the examples of their shade. "Yellow shirt and white socks in the drawer, dark
//! purple shirt and black shirt in the closet" is TidyBot's light/dark rule; sentence
//! embeddings of short names barely tell light from dark ("light blue" is nearer "dark
//! purple" than "white" in all-MiniLM-L6-v2), so the colour is read from the name's words
//! instead, as a point in CIELAB.
//!
//! **Colours.** A colour word that modifies the name (not its head noun: "orange" the
//! fruit is no colour, "orange towel" is) is looked up in [`COLOURS`] (sRGB, the CSS
//! Color Module's values where it names the colour) and becomes CIELAB (D65): L* is how
//! light it is. "Light"/"pale"/"pastel" or "dark"/"deep" before it take CSS's shade
//! where CSS has one ([`SHADES`]: "light blue" is `lightblue`), else move L* halfway
//! toward white or black.
//!
//! **Which explanation.** Three hypotheses about the person's sorting compete on their
//! own examples by leave-one-out: H₀ what things are (the kinship of their names,
//! [`sigma_from_cosine`]), H₁ how light they are (a kernel exp(−ΔL*²/2τ₁²), τ₁ =
//! [`TAU_LIGHTNESS`]) and H₂ their colour (exp(−ΔE²/2τ₂²), the CIE76 distance, τ₂ =
//! [`TAU_COLOUR`]). Under each, an example's receptacle is predicted from the other
//! coloured examples: P_h(r | o) ∝ ε + max_{j in r} k_h(o, j), ε = [`EPSILON`]. Only an
//! example whose receptacle holds another coloured example is informative; with fewer
//! than two of them, or the coloured examples all in one receptacle, colour says nothing.
//! The posterior is π_h ∝ prior_h · Π P_h(r_j | j), with the priors [`PRIOR_NAMES`]
//! against the two colour hypotheses: colour has to earn its place.
//!
//! **Receptacles named for a shade** ("whites basket", "darks bag": a plural shade noun
//! before the head, naming what the receptacle holds, not its own colour as "black bin"
//! does) count as examples of that shade put there ([`receptacle_shade`]): they take
//! part in every hypothesis's leave-one-out prediction of the person's examples (under
//! H₀ they are like nothing, since a name says nothing of kinds; having no hue, they are
//! compared by lightness under H₂ too), and in the predictions for the objects not
//! shown, but are never predicted themselves and never speak for an object.
//!
//! An unshown object with a colour then gets P_colour(r) = (π₁P₁ + π₂P₂)/(π₁ + π₂),
//! mixed into the learned distribution with weight π₁ + π₂ ([`ColourRule::mix`]).

use crate::learn::similarity::Similarity;
use crate::scene::names_derived::sigma_from_cosine;

/// Named colours (sRGB). From the CSS Color Module Level 4 keywords where it names the
/// colour; burgundy, charcoal, cream and mustard, which it lacks, from their common web
/// values. Words that are as often food or drink ("chocolate", "wine", "olive", "lemon")
/// are left out: a "wine bottle" is not wine-coloured.
pub const COLOURS: &[(&str, [u8; 3])] = &[
    ("white", [255, 255, 255]),
    ("black", [0, 0, 0]),
    ("grey", [128, 128, 128]),
    ("gray", [128, 128, 128]),
    ("silver", [192, 192, 192]),
    ("red", [255, 0, 0]),
    ("crimson", [220, 20, 60]),
    ("scarlet", [255, 36, 0]),
    ("maroon", [128, 0, 0]),
    ("burgundy", [128, 0, 32]),
    ("pink", [255, 192, 203]),
    ("orange", [255, 165, 0]),
    ("yellow", [255, 255, 0]),
    ("gold", [255, 215, 0]),
    ("golden", [255, 215, 0]),
    ("mustard", [225, 173, 1]),
    ("cream", [255, 253, 208]),
    ("ivory", [255, 255, 240]),
    ("beige", [245, 245, 220]),
    ("tan", [210, 180, 140]),
    ("khaki", [240, 230, 140]),
    ("brown", [150, 75, 0]),
    ("green", [0, 128, 0]),
    ("teal", [0, 128, 128]),
    ("turquoise", [64, 224, 208]),
    ("cyan", [0, 255, 255]),
    ("blue", [0, 0, 255]),
    ("navy", [0, 0, 128]),
    ("indigo", [75, 0, 130]),
    ("purple", [128, 0, 128]),
    ("violet", [238, 130, 238]),
    ("lilac", [200, 162, 200]),
    ("lavender", [230, 230, 250]),
    ("magenta", [255, 0, 255]),
    ("charcoal", [54, 69, 79]),
];

/// The CSS keywords for a light or dark shade of a colour ("light blue" → `lightblue`),
/// used as they stand; other shades move L* halfway toward white or black. (CSS's
/// `darkgray` is lighter than its `gray`, so dark greys are left to the rule.)
pub const SHADES: &[(&str, [u8; 3])] = &[
    ("lightblue", [173, 216, 230]),
    ("lightgreen", [144, 238, 144]),
    ("lightgrey", [211, 211, 211]),
    ("lightgray", [211, 211, 211]),
    ("lightpink", [255, 182, 193]),
    ("lightyellow", [255, 255, 224]),
    ("lightcyan", [224, 255, 255]),
    ("darkblue", [0, 0, 139]),
    ("darkgreen", [0, 100, 0]),
    ("darkred", [139, 0, 0]),
    ("darkviolet", [148, 0, 211]),
    ("darkorange", [255, 140, 0]),
    ("darkcyan", [0, 139, 139]),
    ("darkmagenta", [139, 0, 139]),
];

/// The plural shade nouns that name what a receptacle holds ("whites basket"), with the
/// lightness they stand for: white's and black's, and for "lights" and "darks" a middle
/// grey's moved halfway toward white or black, as "light" and "dark" move a colour.
pub const RECEPTACLE_SHADES: &[&str] = &["whites", "lights", "darks", "blacks"];

/// The shade a receptacle's name says its contents have ("whites basket", "darks bag"),
/// as a lightness without hue; `None` when no word before the head is one of
/// [`RECEPTACLE_SHADES`].
pub fn receptacle_shade(name: &str) -> Option<Lab> {
    let words = crate::text::words(name);
    let head = words.len().checked_sub(1)?;
    let word = words[..head]
        .iter()
        .find(|w| RECEPTACLE_SHADES.contains(&w.as_str()))?;
    let l = |colour: &str| named_colour(colour).map(|rgb| lab(rgb).l);
    let l = match word.as_str() {
        "whites" => l("white")?,
        "blacks" => l("black")?,
        "lights" => (l("grey")? + 100.0) / 2.0,
        _ => l("grey")? / 2.0,
    };
    Some(Lab { l, a: 0.0, b: 0.0 })
}

/// Kernel widths: ΔL* for the lightness hypothesis, ΔE for the colour one.
pub const TAU_LIGHTNESS: f64 = 15.0;
pub const TAU_COLOUR: f64 = 25.0;
/// The floor of every receptacle in a leave-one-out prediction.
pub const EPSILON: f64 = 0.05;
/// The prior of H₀ (what things are); the colour hypotheses share the rest.
pub const PRIOR_NAMES: f64 = 0.8;

/// A colour in CIELAB (D65).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lab {
    pub l: f64,
    pub a: f64,
    pub b: f64,
}

fn linear(c: u8) -> f64 {
    let c = f64::from(c) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// sRGB → CIELAB (D65 white).
pub fn lab([r, g, b]: [f64; 3]) -> Lab {
    let to_u8 = |x: f64| (x.clamp(0.0, 255.0)).round() as u8;
    let (r, g, b) = (linear(to_u8(r)), linear(to_u8(g)), linear(to_u8(b)));
    let x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
    let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    let z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
    let f = |t: f64| {
        if t > 216.0 / 24389.0 {
            t.cbrt()
        } else {
            (24389.0 / 27.0 * t + 16.0) / 116.0
        }
    };
    let (fx, fy, fz) = (f(x), f(y), f(z));
    Lab {
        l: 116.0 * fy - 16.0,
        a: 500.0 * (fx - fy),
        b: 200.0 * (fy - fz),
    }
}

/// The sRGB of a colour word in [`COLOURS`].
fn named_colour(word: &str) -> Option<[f64; 3]> {
    COLOURS
        .iter()
        .find(|(c, _)| *c == word)
        .map(|(_, rgb)| rgb.map(f64::from))
}

/// The colour a name gives its object, if a colour word modifies it ("dark purple
/// shirt", "white socks"); `None` for "orange" alone or "teddy bear".
pub fn colour_of(name: &str) -> Option<Lab> {
    let words = crate::text::words(name);
    let head = words.len().checked_sub(1)?;
    let (i, rgb) = words[..head]
        .iter()
        .enumerate()
        .find_map(|(i, w)| Some((i, named_colour(w)?)))?;
    let shade = words[..i].iter().rev().find_map(|w| match w.as_str() {
        "dark" | "deep" => Some(("dark", 0.0)),
        "light" | "pale" | "pastel" | "baby" => Some(("light", 100.0)),
        _ => None,
    });
    let Some((kind, toward)) = shade else {
        return Some(lab(rgb));
    };
    let keyword = format!("{kind}{}", words[i]);
    if let Some((_, css)) = SHADES.iter().find(|(k, _)| *k == keyword) {
        return Some(lab(css.map(f64::from)));
    }
    let c = lab(rgb);
    Some(Lab {
        l: (c.l + toward) / 2.0,
        ..c
    })
}

/// The kernel of hypothesis h (1: lightness, 2: colour) between two colours (by
/// lightness alone when one of them has no hue: a receptacle's shade).
fn kernel(h: usize, x: &Lab, y: &Example) -> f64 {
    let (hue, y) = (y.object.is_some(), &y.colour);
    if h == 1 || !hue {
        let d = x.l - y.l;
        (-(d * d) / (2.0 * TAU_LIGHTNESS * TAU_LIGHTNESS)).exp()
    } else {
        let d2 = (x.l - y.l).powi(2) + (x.a - y.a).powi(2) + (x.b - y.b).powi(2);
        (-d2 / (2.0 * TAU_COLOUR * TAU_COLOUR)).exp()
    }
}

/// A coloured example: a shown object (or a receptacle's name, [`receptacle_shade`]),
/// its colour and its receptacle.
#[derive(Debug, Clone, PartialEq)]
struct Example {
    /// The shown object; `None` for a receptacle named for a shade.
    object: Option<usize>,
    /// Its colour; a receptacle's shade is a lightness alone (no hue).
    colour: Lab,
    receptacle: usize,
}

/// What the person's coloured examples say: the posterior of the two colour hypotheses
/// and the examples themselves.
#[derive(Debug, Clone, PartialEq)]
pub struct ColourRule {
    /// π₁ (lightness) and π₂ (colour).
    pub posterior: [f64; 2],
    examples: Vec<Example>,
    m: usize,
}

impl ColourRule {
    /// Weigh the hypotheses on the shown objects (`shown[j]`: the receptacle of j) of a
    /// room with object `names` and the `receptacles`' names (those named for a shade
    /// count as examples too); `None` when colour cannot be told from the examples.
    pub fn learn(
        names: &[&str],
        receptacles: &[&str],
        shown: &[Option<usize>],
        m: usize,
        similarity: Option<&Similarity>,
    ) -> Option<ColourRule> {
        let objects = shown.iter().enumerate().filter_map(|(j, r)| {
            Some(Example {
                object: Some(j),
                colour: colour_of(names.get(j)?)?,
                receptacle: (*r)?,
            })
        });
        let named = receptacles.iter().enumerate().filter_map(|(r, name)| {
            let shade = receptacle_shade(name)?;
            Some(Example {
                object: None,
                colour: shade,
                receptacle: r,
            })
        });
        let examples: Vec<Example> = objects.chain(named).filter(|e| e.receptacle < m).collect();
        let first = examples.first()?.receptacle;
        if examples.iter().all(|e| e.receptacle == first) {
            return None;
        }
        // The shown objects whose receptacle holds another example: what is predicted.
        let informative: Vec<usize> = (0..examples.len())
            .filter(|&i| {
                let r = examples[i].receptacle;
                examples[i].object.is_some()
                    && examples
                        .iter()
                        .enumerate()
                        .any(|(k, e)| k != i && e.receptacle == r)
            })
            .collect();
        if informative.len() < 2 {
            return None;
        }
        let names_kernel = |o: usize, j: usize| {
            similarity.map_or(0.0, |s| {
                let (full, heads) = s.get(o, j);
                sigma_from_cosine(full, heads).max(0.0)
            })
        };
        let mut log_l = [0.0f64; 3];
        for &i in &informative {
            let Example {
                object: Some(o),
                colour: col,
                receptacle: truth,
            } = examples[i]
            else {
                continue;
            };
            for (h, l) in log_l.iter_mut().enumerate() {
                let mut best = vec![0.0f64; m];
                for (k, e) in examples.iter().enumerate() {
                    if k == i {
                        continue;
                    }
                    let kv = match (h, e.object) {
                        (0, Some(j)) => names_kernel(o, j),
                        // A receptacle's name says nothing of what things are.
                        (0, None) => 0.0,
                        _ => kernel(h, &col, e),
                    };
                    best[e.receptacle] = best[e.receptacle].max(kv);
                }
                let z: f64 = best.iter().map(|b| EPSILON + b).sum();
                *l += ((EPSILON + best[truth]) / z).ln();
            }
        }
        let prior = [
            PRIOR_NAMES,
            (1.0 - PRIOR_NAMES) / 2.0,
            (1.0 - PRIOR_NAMES) / 2.0,
        ];
        let top = (0..3)
            .map(|h| prior[h].ln() + log_l[h])
            .fold(f64::NEG_INFINITY, f64::max);
        let w: Vec<f64> = (0..3)
            .map(|h| (prior[h].ln() + log_l[h] - top).exp())
            .collect();
        let z: f64 = w.iter().sum();
        Some(ColourRule {
            posterior: [w[1] / z, w[2] / z],
            examples,
            m,
        })
    }

    /// How many shown objects had a colour.
    pub fn coloured_examples(&self) -> usize {
        self.examples.iter().filter(|e| e.object.is_some()).count()
    }

    /// How many receptacles are named for a shade ([`receptacle_shade`]).
    pub fn named_receptacles(&self) -> usize {
        self.examples.len() - self.coloured_examples()
    }

    /// π₁ + π₂: how sure it is that the person sorts by colour.
    pub fn strength(&self) -> f64 {
        self.posterior[0] + self.posterior[1]
    }

    /// Did lightness (rather than colour) win?
    pub fn by_lightness(&self) -> bool {
        self.posterior[0] >= self.posterior[1]
    }

    /// One line for the person: what the examples say about sorting by colour.
    pub fn describe(&self) -> String {
        let named = match self.named_receptacles() {
            0 => String::new(),
            n => format!(" and {n} receptacle(s) named for a shade"),
        };
        format!(
            "sorting by {}: posterior {:.2} from {} coloured example(s){named} (lightness {:.2}, colour {:.2}, what things are {:.2})",
            self.sorted_by(),
            self.strength(),
            self.coloured_examples(),
            self.posterior[0],
            self.posterior[1],
            1.0 - self.strength()
        )
    }

    /// What the person sorts by, in words: "how light or dark things are" or "colour".
    pub fn sorted_by(&self) -> &'static str {
        if self.by_lightness() {
            "how light or dark things are"
        } else {
            "colour"
        }
    }

    /// P_colour(r) for an object named `name`, with the example nearest in colour per
    /// receptacle; `None` when the name has no colour.
    pub fn predict(&self, name: &str) -> Option<(Vec<f64>, Vec<Option<usize>>)> {
        let col = colour_of(name)?;
        let s = self.strength();
        if s <= 0.0 {
            return None;
        }
        let mut p = vec![0.0; self.m];
        let mut nearest: Vec<(f64, Option<usize>)> = vec![(0.0, None); self.m];
        for h in 1..=2 {
            let pi = self.posterior[h - 1] / s;
            let mut best = vec![0.0f64; self.m];
            for e in &self.examples {
                let (k, r) = (kernel(h, &col, e), e.receptacle);
                best[r] = best[r].max(k);
                // Only a shown object speaks for its receptacle.
                if e.object.is_some() && k > nearest[r].0 {
                    nearest[r] = (k, e.object);
                }
            }
            let z: f64 = best.iter().map(|b| EPSILON + b).sum();
            for (pr, b) in p.iter_mut().zip(&best) {
                *pr += pi * (EPSILON + b) / z;
            }
        }
        Some((p, nearest.into_iter().map(|n| n.1).collect()))
    }

    /// Mix P_colour into a learned distribution `post` (any scale) with weight
    /// [`ColourRule::strength`]; `post` is returned normalised.
    pub fn mix(&self, post: &[f64], colour: &[f64]) -> Vec<f64> {
        let z: f64 = post.iter().sum();
        let s = self.strength();
        post.iter()
            .zip(colour)
            .map(|(p, c)| (1.0 - s) * if z > 0.0 { p / z } else { 0.0 } + s * c)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_are_read_from_the_modifiers() {
        let white = colour_of("white socks").expect("white");
        assert!((white.l - 100.0).abs() < 0.1, "{white:?}");
        let black = colour_of("black shirt").expect("black");
        assert!(black.l.abs() < 0.1);
        let green = colour_of("green jacket").expect("green").l;
        let dark = colour_of("dark green jacket").expect("dark green").l;
        let light = colour_of("Light-Green jacket").expect("light green").l;
        assert!(dark < green && green < light, "{dark} {green} {light}");
        // CSS's own shade where it has one; halfway in L* where it does not.
        let blue = colour_of("blue mug").expect("blue").l;
        let light_blue = colour_of("light blue blouse").expect("light blue").l;
        assert!((light_blue - lab([173.0, 216.0, 230.0]).l).abs() < 1e-9);
        assert!(light_blue > blue);
        let grey = colour_of("grey mug").expect("grey").l;
        let dark_grey = colour_of("dark grey trousers").expect("dark grey").l;
        assert!((dark_grey - grey / 2.0).abs() < 1e-9);
        assert!(colour_of("navy jeans").expect("navy").l < 20.0);
        assert!(colour_of("cream sweater").expect("cream").l > 95.0);
        // Not a colour: the head noun, a name without one, food words.
        assert_eq!(colour_of("orange"), None);
        assert_eq!(colour_of("teddy bear"), None);
        assert_eq!(colour_of("wine bottle"), None);
        assert_eq!(colour_of(""), None);
        assert!(colour_of("orange towel").is_some());
    }

    fn names_sim(n: usize) -> Similarity {
        // Every name equally unlike every other: H₀ explains nothing.
        let m: Vec<Vec<f32>> = (0..n)
            .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.3 }).collect())
            .collect();
        Similarity::new(m.clone(), m).expect("square")
    }

    #[test]
    fn light_and_dark_examples_make_a_rule() {
        let names = [
            "yellow shirt",
            "white socks",
            "dark purple shirt",
            "black shirt",
            "cream sweater",
            "navy jeans",
        ];
        let shown = [Some(0), Some(0), Some(1), Some(1), None, None];
        let sim = names_sim(names.len());
        let rule = ColourRule::learn(&names, &["drawer", "closet"], &shown, 2, Some(&sim))
            .expect("a colour rule");
        assert!(rule.strength() > 0.5, "{:?}", rule.posterior);
        assert!(
            rule.describe()
                .starts_with("sorting by how light or dark things are: posterior"),
            "{}",
            rule.describe()
        );
        let (p, nearest) = rule.predict("cream sweater").expect("a colour");
        assert!(p[0] > 0.8, "{p:?}");
        assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-9);
        assert!(nearest[0].is_some());
        let (p, _) = rule.predict("navy jeans").expect("a colour");
        assert!(p[1] > 0.8, "{p:?}");
        assert!(rule.predict("socks").is_none());
        let mixed = rule.mix(&[3.0, 1.0], &[0.0, 1.0]);
        assert!((mixed.iter().sum::<f64>() - 1.0).abs() < 1e-9);
    }

    #[test]
    fn receptacles_named_for_a_shade_are_examples_of_it() {
        let l = |name: &str| receptacle_shade(name).map(|c| c.l);
        assert!((l("whites basket").expect("whites") - 100.0).abs() < 0.1);
        assert!(l("blacks bin").expect("blacks").abs() < 0.1);
        let grey = colour_of("grey mug").expect("grey").l;
        assert!((l("darks basket").expect("darks") - grey / 2.0).abs() < 1e-9);
        assert!((l("Lights bag").expect("lights") - (grey + 100.0) / 2.0).abs() < 1e-9);
        // A receptacle's own colour, or the shade as its head noun: no example.
        assert_eq!(l("black bin"), None);
        assert_eq!(l("whites"), None);
        assert_eq!(l("delicates bag"), None);

        // One dark example alone in its receptacle says nothing by itself; beside the
        // darks basket's name it does, and the navy hoodie follows it there, the black
        // jeans speaking for it.
        let names = [
            "white t-shirt",
            "black jeans",
            "silk scarf",
            "white socks",
            "navy hoodie",
        ];
        let shown = [Some(0), Some(1), Some(2), Some(0), None];
        let sim = names_sim(names.len());
        let plain = ["basket", "hamper", "bag"];
        let weak = ColourRule::learn(&names, &plain, &shown, 3, Some(&sim)).expect("coloured");
        let named = ["whites basket", "darks basket", "delicates bag"];
        let rule = ColourRule::learn(&names, &named, &shown, 3, Some(&sim)).expect("coloured");
        assert!(rule.strength() > 0.5, "{:?}", rule.posterior);
        assert!(weak.strength() < rule.strength(), "{:?}", weak.posterior);
        assert_eq!((rule.coloured_examples(), rule.named_receptacles()), (3, 2));
        assert!(
            rule.describe()
                .contains("from 3 coloured example(s) and 2 receptacle(s) named for a shade"),
            "{}",
            rule.describe()
        );
        let (p, nearest) = rule.predict("navy hoodie").expect("navy");
        assert!(p[1] > 0.5, "{p:?}");
        assert_eq!(
            nearest[1],
            Some(1),
            "the black jeans, not the basket's name"
        );
    }

    #[test]
    fn colour_that_does_not_explain_the_examples_stays_out() {
        // Sorted by what things are: a red and a green apple in the bowl, a red and a
        // green shirt in the drawer.
        let names = ["red apple", "green apple", "red shirt", "green shirt"];
        let shown = [Some(0), Some(0), Some(1), Some(1)];
        let full = vec![
            vec![1.0, 0.8, 0.3, 0.2],
            vec![0.8, 1.0, 0.2, 0.3],
            vec![0.3, 0.2, 1.0, 0.8],
            vec![0.2, 0.3, 0.8, 1.0],
        ];
        let sim = Similarity::new(full.clone(), full).expect("square");
        let rule = ColourRule::learn(&names, &["drawer", "closet"], &shown, 2, Some(&sim))
            .expect("coloured examples");
        assert!(rule.strength() < 0.05, "{:?}", rule.posterior);
        // One example per receptacle: nothing to tell the hypotheses apart.
        let shown = [Some(0), None, Some(1), None];
        assert!(ColourRule::learn(&names, &["drawer", "closet"], &shown, 2, Some(&sim)).is_none());
        // All in one receptacle: nothing either.
        let shown = [Some(0), Some(0), Some(0), Some(0)];
        assert!(ColourRule::learn(&names, &["drawer", "closet"], &shown, 2, Some(&sim)).is_none());
    }
}

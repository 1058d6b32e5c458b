//! Learning from how the person arranges things — the paper's Task-1 estimation: a
//! [`demo::Demonstration`] is where they put (some of) the room's objects; [`personal`]
//! turns it into personal priors blended with the population's, and [`weights`] infers
//! the weights under which their arrangement is closest to optimal. [`housekeep`] is the
//! population evidence for rooms given as a list of names. [`rules`] conditions the
//! objects not shown on the person's rules, as an LLM read them from the demonstration.
//! [`wordnet`] is the kinship of names from WordNet's noun hierarchy. [`ask`] says which
//! objects the person would do best to show next.

pub mod ask;
pub mod colour;
pub mod demo;
pub mod generalise;
pub mod housekeep;
pub mod personal;
pub mod prototypes;
pub mod reach;
pub mod rules;
pub mod similarity;
pub mod weights;
pub mod wordnet;

pub use demo::{DemoError, Demonstration, Placement};
pub use personal::{Learned, personalize, personalize_with};
pub use rules::condition_on_rules;
pub use similarity::Similarity;
pub use weights::{Inferred, infer};

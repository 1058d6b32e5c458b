//! The example utterances the conversation offers.

/// Example utterances shown by "help" and when nothing was understood.
pub const EXAMPLES: &[&str] = &[
    "convenience matters more to me",
    "I don't care what other people would expect",
    "group related things together much more",
    "a bit less about layout",
    "make spatial 0.5",
    "reset to my questionnaire",
    "I use the tea towel every day",
    "keep the kettle on the island",
    "keep the apples with the bananas",
    "keep all the fruit in the bowl",
    "never put the cleaner in the upper cupboards",
    "why is the kettle on the countertop?",
    "why not the drawers?",
    "what matters most to me?",
    "show weights",
    "what changed?",
    "undo",
    "replan",
    "quit",
];

//! The store's clock: event and cache timestamps.

use std::time::{SystemTime, UNIX_EPOCH};
use whereto_core::profile::time::format_rfc3339;

/// Now, as `YYYY-MM-DDTHH:MM:SS.mmmZ`.
pub fn now_rfc3339() -> String {
    let d = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .unwrap_or_default();
    format_rfc3339(d.as_secs() as i64, d.subsec_millis())
}

#[cfg(test)]
mod tests {
    #[test]
    fn now_is_rfc3339() {
        assert!(whereto_core::profile::time::is_rfc3339(
            &super::now_rfc3339()
        ));
    }
}

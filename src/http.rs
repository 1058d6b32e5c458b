//! The one place HTTP clients are built (the LLM client, the embedding client, model
//! downloads): TLS through rustls with the `ring` provider, which needs no C build
//! beyond `ring`'s own (no cmake, no aws-lc-sys).

use std::sync::Once;

static PROVIDER: Once = Once::new();

/// A `reqwest` client builder with whereto's user agent and the TLS provider installed.
pub fn client_builder() -> reqwest::ClientBuilder {
    PROVIDER.call_once(|| {
        // rustls deprecates ring's provider because it lacks post-quantum key exchange;
        // the alternative (aws-lc-rs) costs a cmake C build on every fresh machine. The
        // classical X25519/P-256 exchanges are what the OpenAI-compatible servers offer.
        // Installing fails only when another provider was installed first: fine too.
        #[allow(deprecated)]
        let provider = rustls::crypto::ring::default_provider();
        let _ = provider.install_default();
    });
    reqwest::Client::builder().user_agent(concat!("whereto/", env!("CARGO_PKG_VERSION")))
}

#[cfg(test)]
mod tests {
    #[test]
    fn builds_a_tls_capable_client() {
        assert!(super::client_builder().build().is_ok());
    }
}

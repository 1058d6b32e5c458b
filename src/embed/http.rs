//! A private tokio runtime for the blocking embedding API (as the chat client does): a
//! request runs on it and the caller waits on a plain channel, so this works from a
//! plain thread and from inside another runtime alike. And the one download the model
//! install makes per file ([`fetch`]), which a stalled server cannot hold.

use super::error::EmbedError;
use std::future::Future;
use std::time::Duration;

pub(crate) struct Runner {
    rt: Option<tokio::runtime::Runtime>,
}

impl Runner {
    pub(crate) fn new(name: &str) -> std::io::Result<Self> {
        let rt = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(1)
            .thread_name(name)
            .enable_all()
            .build()?;
        Ok(Runner { rt: Some(rt) })
    }

    /// Run `fut` to completion; `None` if the runtime is gone or the task died.
    pub(crate) fn run<F>(&self, fut: F) -> Option<F::Output>
    where
        F: Future + Send + 'static,
        F::Output: Send + 'static,
    {
        let rt = self.rt.as_ref()?;
        let (tx, rx) = std::sync::mpsc::channel();
        rt.spawn(async move {
            let _ = tx.send(fut.await);
        });
        rx.recv().ok()
    }
}

impl Drop for Runner {
    fn drop(&mut self) {
        // Dropping a runtime blocks, which panics inside another runtime; this does not.
        if let Some(rt) = self.rt.take() {
            rt.shutdown_background();
        }
    }
}

/// How a download failed: worth another attempt (why, and the server's `Retry-After`), not
/// worth one, or a local failure of the sink.
pub(crate) enum Fetch {
    Retry(String, Option<Duration>),
    Fatal(String),
    Local(EmbedError),
}

/// The least a download must bring in each `read_timeout` window: below it, the transfer
/// has stalled (a server that sends a byte now and then would otherwise hold the
/// install, since the read timeout restarts with every byte) and is retried.
pub(crate) const MIN_BYTES_PER_WINDOW: u64 = 16 * 1024;

/// Where a download's bytes go (checked as they arrive).
pub(crate) trait Sink: Send {
    fn write(&mut self, chunk: &[u8]) -> Result<(), EmbedError>;
}

/// GET `url` into `w`: `limit` bytes exactly (a `Content-Length` that differs is refused
/// at once), with at least [`MIN_BYTES_PER_WINDOW`] arriving in every `window`
/// (the sink checks the bytes themselves).
pub(crate) async fn fetch<W: Sink>(
    client: reqwest::Client,
    url: String,
    mut w: W,
    limit: u64,
    window: Duration,
) -> Result<W, Fetch> {
    let describe = |e: &reqwest::Error| {
        if e.is_timeout() {
            "no data within the timeout".to_string()
        } else if e.is_connect() {
            format!(
                "could not connect ({})",
                crate::llm::transport::connect_detail(e)
            )
        } else {
            crate::text::sanitize_snippet(&e.to_string(), 200)
        }
    };
    let mut resp = match client.get(&url).send().await {
        Ok(r) => r,
        Err(e) if e.is_timeout() => return Err(Fetch::Retry(describe(&e), None)),
        Err(e) => return Err(Fetch::Fatal(describe(&e))),
    };
    let status = resp.status();
    if !status.is_success() {
        let ra = crate::llm::transport::retry_after(resp.headers());
        let why = format!("HTTP {status}");
        return Err(if status.as_u16() == 429 || status.is_server_error() {
            Fetch::Retry(why, ra)
        } else {
            Fetch::Fatal(why)
        });
    }
    if let Some(len) = resp.content_length()
        && len != limit
    {
        return Err(Fetch::Fatal(format!(
            "the server offers {len} bytes, the pinned file has {limit}"
        )));
    }
    let stalled = |got: u64| {
        Fetch::Retry(
            format!(
                "the download stalled: {got} bytes in {} s (at least {} KiB expected)",
                window.as_secs(),
                MIN_BYTES_PER_WINDOW / 1024
            ),
            None,
        )
    };
    let mut since = tokio::time::Instant::now();
    let mut got: u64 = 0;
    loop {
        let left = window.saturating_sub(since.elapsed());
        match tokio::time::timeout(left, resp.chunk()).await {
            Ok(Ok(Some(bytes))) => {
                got += bytes.len() as u64;
                w.write(&bytes).map_err(Fetch::Local)?;
            }
            Ok(Ok(None)) => return Ok(w),
            Ok(Err(e)) => return Err(Fetch::Retry(describe(&e), None)),
            Err(_) => {}
        }
        if since.elapsed() >= window {
            if got < MIN_BYTES_PER_WINDOW {
                return Err(stalled(got));
            }
            since = tokio::time::Instant::now();
            got = 0;
        }
    }
}

//! One POST to an OpenAI-compatible server, shared by the chat client
//! (`/chat/completions`) and the embedding client (`/embeddings`), so that both stand up
//! to a server in the same ways:
//!
//! - the key goes in `bearer_auth` and nowhere else;
//! - each attempt has an overall deadline (connect + read timeout) on top of the read
//!   timeout, which restarts with every byte: a server that drips a byte a second does
//!   not hold the client;
//! - the reply body is read in chunks up to a cap and refused beyond it, whether or not
//!   the server sent a `Content-Length`;
//! - HTTP 429 and (when `repeat_server_error` says so) 5xx are retried with exponential
//!   backoff honouring `Retry-After`; `insufficient_quota`, 401/403 and other statuses
//!   are not; a timeout is retried once;
//! - every text from the server or the transport passes through the [`Redactor`] before
//!   it is kept (an error body may echo the key or the URL's password).

use super::config::LlmConfig;
use super::error::Problem;
use super::redact::Redactor;
use crate::text::sanitize_snippet;
use serde_json::Value;
use std::time::Duration;

/// Where and how to post: the client, the server's settings and secrets, the endpoint.
pub(crate) struct Exchange {
    pub(crate) client: reqwest::Client,
    pub(crate) config: LlmConfig,
    pub(crate) redactor: Redactor,
    /// The endpoint URL, e.g. `{base_url}/embeddings`.
    pub(crate) url: String,
    /// The largest reply body read; a longer one is refused, never held whole.
    pub(crate) max_bytes: usize,
    /// What the log calls a request ("chat completion", "embeddings").
    pub(crate) what: &'static str,
}

impl Exchange {
    /// POST `body` until a 2xx reply (its text), or what went wrong.
    /// `repeat_server_error(body)`: is a 5xx with this (redacted) body worth asking again?
    pub(crate) async fn post(
        self,
        body: Value,
        repeat_server_error: impl Fn(&str) -> bool,
    ) -> Result<String, Problem> {
        let Exchange {
            client,
            config,
            redactor,
            url,
            max_bytes,
            what,
        } = self;
        let mut attempts: u32 = 0;
        let mut retries: u32 = 0;
        let mut timeouts: u32 = 0;
        loop {
            attempts += 1;
            tracing::debug!(
                target: "whereto::llm",
                server = redactor.shown_url(),
                model = %config.model,
                attempt = attempts,
                "{what} request"
            );
            let mut rb = client
                .post(&url)
                .timeout(config.connect_timeout + config.read_timeout)
                .json(&body);
            if let Some(key) = &config.api_key {
                rb = rb.bearer_auth(key.expose());
            }
            let timeout_problem = || Problem::Timeout {
                secs: config.read_timeout.as_secs(),
                attempts,
            };
            let resp = match rb.send().await {
                Ok(r) => r,
                Err(e) if e.is_timeout() => {
                    if timeouts < 1 {
                        timeouts += 1;
                        continue;
                    }
                    return Err(if e.is_connect() {
                        Problem::Connect {
                            detail: format!(
                                "no connection within {} s",
                                config.connect_timeout.as_secs()
                            ),
                        }
                    } else {
                        timeout_problem()
                    });
                }
                Err(e) if e.is_connect() => {
                    return Err(Problem::Connect {
                        detail: redactor.text(&connect_detail(&e)),
                    });
                }
                Err(e) => {
                    return Err(Problem::Transport {
                        detail: sanitize_snippet(&redactor.text(&e.to_string()), 240),
                    });
                }
            };
            let status = resp.status().as_u16();
            let ra = retry_after(resp.headers());
            let text = match read_body(resp, config.read_timeout, max_bytes).await {
                Ok(t) => t,
                Err(BodyError::Timeout) => {
                    if timeouts < 1 {
                        timeouts += 1;
                        continue;
                    }
                    return Err(timeout_problem());
                }
                Err(BodyError::TooLarge) => {
                    return Err(Problem::BadReply {
                        detail: format!(
                            "the reply is larger than {} MiB; refused",
                            max_bytes / (1024 * 1024)
                        ),
                    });
                }
                Err(BodyError::Other(e)) => {
                    return Err(Problem::BadReply {
                        detail: format!(
                            "the reply body could not be read ({})",
                            sanitize_snippet(&redactor.text(&e), 200)
                        ),
                    });
                }
            };
            tracing::debug!(target: "whereto::llm", status, bytes = text.len(), "reply");
            if (200..300).contains(&status) {
                return Ok(text);
            }
            // An error body may echo the key or the URL: never keep them.
            let text = redactor.text(&text);
            let detail = error_detail(&text);
            let transient = match status {
                429 => {
                    if text.contains("insufficient_quota") {
                        return Err(Problem::Quota { detail });
                    }
                    true
                }
                s if s >= 500 => repeat_server_error(&text),
                _ => false,
            };
            if !transient || retries >= config.max_retries {
                return Err(Problem::Status {
                    status,
                    body: text,
                    detail,
                    attempts,
                });
            }
            let delay = config.backoff.delay(retries, ra);
            retries += 1;
            tokio::time::sleep(delay).await;
        }
    }
}

/// A one-line, sanitised summary of an error body (the server's `error.message` when it
/// sends the OpenAI error shape).
pub(crate) fn error_detail(body: &str) -> String {
    let parsed: Option<Value> = serde_json::from_str(body).ok();
    let msg = parsed.as_ref().and_then(|v| {
        v.pointer("/error/message")
            .and_then(Value::as_str)
            .map(str::to_string)
            .or_else(|| v.get("error").and_then(Value::as_str).map(str::to_string))
            .or_else(|| {
                v.get("detail").map(|d| {
                    d.as_str()
                        .map(str::to_string)
                        .unwrap_or_else(|| d.to_string())
                })
            })
            .or_else(|| v.get("message").and_then(Value::as_str).map(str::to_string))
    });
    sanitize_snippet(msg.as_deref().unwrap_or(body), 240)
}

/// A `Retry-After` header in seconds (capped at an hour).
pub(crate) fn retry_after(headers: &reqwest::header::HeaderMap) -> Option<Duration> {
    let v = headers.get(reqwest::header::RETRY_AFTER)?.to_str().ok()?;
    let secs: f64 = v.trim().parse().ok()?;
    (secs.is_finite() && secs >= 0.0).then(|| Duration::from_secs_f64(secs.min(3600.0)))
}

/// The innermost cause of a connection failure, in a few words.
pub(crate) fn connect_detail(e: &reqwest::Error) -> String {
    let mut source: Option<&dyn std::error::Error> = Some(e);
    let mut last = String::new();
    while let Some(s) = source {
        last = s.to_string();
        source = s.source();
    }
    let l = last.to_ascii_lowercase();
    if l.contains("refused") {
        "connection refused".into()
    } else if l.contains("dns") || l.contains("resolve") || l.contains("lookup") {
        format!(
            "the host name did not resolve: {}",
            sanitize_snippet(&last, 160)
        )
    } else {
        sanitize_snippet(&last, 200)
    }
}

/// Why a body could not be read in full.
#[derive(Debug, PartialEq)]
enum BodyError {
    Timeout,
    TooLarge,
    Other(String),
}

/// Read a reply body in chunks: at most `max_bytes`, and all of it within `within`.
async fn read_body(
    resp: reqwest::Response,
    within: Duration,
    max_bytes: usize,
) -> Result<String, BodyError> {
    if resp.content_length().is_some_and(|n| n > max_bytes as u64) {
        return Err(BodyError::TooLarge);
    }
    let read = async move {
        let mut resp = resp;
        let mut body: Vec<u8> = Vec::new();
        loop {
            match resp.chunk().await {
                Ok(Some(chunk)) => {
                    if body.len() + chunk.len() > max_bytes {
                        return Err(BodyError::TooLarge);
                    }
                    body.extend_from_slice(&chunk);
                }
                Ok(None) => break,
                Err(e) if e.is_timeout() => return Err(BodyError::Timeout),
                Err(e) => return Err(BodyError::Other(e.to_string())),
            }
        }
        Ok(String::from_utf8_lossy(&body).into_owned())
    };
    match tokio::time::timeout(within, read).await {
        Ok(r) => r,
        Err(_) => Err(BodyError::Timeout),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::{Read, Write};

    #[test]
    fn error_detail_prefers_the_message() {
        assert_eq!(
            error_detail(r#"{"error":{"message":"bad key","type":"x"}}"#),
            "bad key"
        );
        assert_eq!(error_detail("plain\u{1b}[31m text"), "plain text");
    }

    /// A server that answers once with a chunked body (no `Content-Length`) of `chunks`
    /// chunks of `size` bytes.
    fn chunked_server(chunks: usize, size: usize) -> String {
        let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        let addr = listener.local_addr().unwrap();
        std::thread::spawn(move || {
            let Ok((mut s, _)) = listener.accept() else {
                return;
            };
            let mut buf = [0u8; 8192];
            let _ = s.read(&mut buf);
            let head = "HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n";
            let _ = s.write_all(head.as_bytes());
            let chunk = format!("{size:x}\r\n{}\r\n", "x".repeat(size));
            for _ in 0..chunks {
                if s.write_all(chunk.as_bytes()).is_err() {
                    return;
                }
            }
            let _ = s.write_all(b"0\r\n\r\n");
        });
        format!("http://{addr}/")
    }

    fn read(url: &str, max_bytes: usize) -> Result<String, BodyError> {
        let rt = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .unwrap();
        rt.block_on(async {
            let resp = reqwest::get(url).await.unwrap();
            read_body(resp, Duration::from_secs(10), max_bytes).await
        })
    }

    #[test]
    fn a_chunked_body_is_read_up_to_the_cap_and_refused_beyond_it() {
        assert_eq!(
            read(&chunked_server(4, 256), 1024).map(|b| b.len()),
            Ok(1024)
        );
        assert_eq!(
            read(&chunked_server(5, 256), 1024),
            Err(BodyError::TooLarge)
        );
    }
}

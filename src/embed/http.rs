//! A private tokio runtime for the blocking embedding API (as the chat client does): a
//! request runs on it and the caller waits on a plain channel, so this works from a
//! plain thread and from inside another runtime alike.

use std::future::Future;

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

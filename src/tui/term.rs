//! The real terminal: set up with [`ratatui::try_init`] (raw mode, alternate screen and
//! a panic hook that restores the terminal), an input thread that forwards key and resize
//! events into the loop's channel, and [`run_terminal`], which restores the terminal on
//! every way out (quit, Ctrl-C, an error; a panic via the hook).

use super::app::App;
use super::log;
use super::runtime::{LoopEvent, Runtime, TuiError, run};
use crossterm::event::{self, Event};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender};
use std::thread::JoinHandle;
use std::time::Duration;

/// The thread reading terminal events; stopped (and joined) on drop.
pub struct InputThread {
    stop: Arc<AtomicBool>,
    handle: Option<JoinHandle<()>>,
}

impl InputThread {
    pub fn spawn(tx: Sender<LoopEvent>) -> std::io::Result<InputThread> {
        let stop = Arc::new(AtomicBool::new(false));
        let flag = stop.clone();
        let handle = std::thread::Builder::new()
            .name("whereto-input".into())
            .spawn(move || {
                while !flag.load(Ordering::Relaxed) {
                    match event::poll(Duration::from_millis(100)) {
                        Ok(true) => {}
                        Ok(false) => continue,
                        Err(e) => {
                            log::line(&format!("reading the terminal: {e}"));
                            break;
                        }
                    }
                    let ev = match event::read() {
                        Ok(Event::Key(k)) => LoopEvent::Key(k),
                        Ok(Event::Resize(w, h)) => LoopEvent::Resize(w, h),
                        Ok(_) => continue,
                        Err(e) => {
                            log::line(&format!("reading the terminal: {e}"));
                            break;
                        }
                    };
                    if tx.send(ev).is_err() {
                        break;
                    }
                }
            })?;
        Ok(InputThread {
            stop,
            handle: Some(handle),
        })
    }
}

impl Drop for InputThread {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

/// Run the app in the real terminal; the terminal is restored before this returns.
pub fn run_terminal(
    app: &mut App,
    runtime: &mut Runtime,
    tx: Sender<LoopEvent>,
    rx: &Receiver<LoopEvent>,
) -> Result<(), TuiError> {
    let mut terminal = ratatui::try_init()?;
    let result = match InputThread::spawn(tx) {
        Ok(input) => {
            let r = run(&mut terminal, app, runtime, rx);
            drop(input);
            r
        }
        Err(e) => Err(TuiError::Io(e)),
    };
    ratatui::restore();
    if let Err(e) = &result {
        log::line(&format!("ended with an error: {e}"));
    }
    result
}

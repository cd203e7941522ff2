//! A process-wide listener for the FMI calls the importer makes, told each
//! function's name before the call: `cosim check`'s scenario children report it, so
//! the checker can name the last call when an FMU crashes or hangs. Off by default;
//! then a call costs one relaxed atomic load here.

use std::sync::atomic::{AtomicUsize, Ordering};

static LISTENER: AtomicUsize = AtomicUsize::new(0);

/// Every later FMI call made through this crate is first told to `listener`.
pub fn listen(listener: fn(&'static str)) {
    LISTENER.store(listener as usize, Ordering::Release);
}

pub(crate) fn calling(function: &'static str) {
    let listener = LISTENER.load(Ordering::Relaxed);
    if listener != 0 {
        // SAFETY: only `listen` stores here, and it stores a `fn(&'static str)`.
        let listener: fn(&'static str) = unsafe { std::mem::transmute(listener) };
        listener(function);
    }
}

//! A process-wide listener for the FMI calls the importer makes, told each
//! function's name and arguments before the call: `cosim check`'s scenario children
//! report them, so the checker can name the call when an FMU crashes or hangs in it.
//! Off by default; then a call costs one atomic load here (the arguments are
//! formatted only for a listener).

use std::fmt::Arguments;
use std::sync::OnceLock;

/// Told each call's function name and its arguments.
pub type Listener = fn(&'static str, Arguments);

static LISTENER: OnceLock<Listener> = OnceLock::new();

/// Every later FMI call made through this crate is first told to `listener`; one
/// listener per process (a second is ignored).
pub fn listen(listener: Listener) {
    let _ = LISTENER.set(listener);
}

pub(crate) fn calling(function: &'static str, arguments: Arguments) {
    if let Some(listener) = LISTENER.get() {
        listener(function, arguments);
    }
}

/// Value references as a call's argument: the first few and the count.
pub(crate) struct References<'a>(pub &'a [u32]);

impl std::fmt::Display for References<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        const SHOWN: usize = 4;
        let shown: Vec<String> = self.0.iter().take(SHOWN).map(u32::to_string).collect();
        let more = if self.0.len() > SHOWN { ", …" } else { "" };
        write!(f, "vr = [{}{more}] (n = {})", shown.join(", "), self.0.len())
    }
}

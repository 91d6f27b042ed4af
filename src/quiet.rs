//! The sweep's quiet switch: whether the pipeline skips its explanatory texts (check names and
//! details, notes, the defaulted-key list) on this thread. The what-if workers set it, as a
//! sweep ranks on numbers and re-runs the variants it reports. It is for speed only: a
//! judgement never depends on it, and an error's text never goes through it (an error is built
//! with `format!`, so that a quiet sweep still says why a variant failed).

thread_local! {
    static QUIET: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Whether the pipeline skips its explanatory texts on this thread.
pub fn quiet() -> bool {
    QUIET.with(|q| q.get())
}

/// Runs `f` with explanatory texts skipped (see [`quiet`]).
pub fn with_quiet<T>(f: impl FnOnce() -> T) -> T {
    let before = QUIET.with(|q| q.replace(true));
    let out = f();
    QUIET.with(|q| q.set(before));
    out
}

thread_local! {
    static REUSE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Whether a sweep's stages may reuse results of earlier variants on this thread: the switch
/// behind `rating::reuse::within` and `on`, kept here, below every stage, so that the
/// tooth-count search (`gears`, a layer below `rating`) reads the same switch.
pub fn reuse_on() -> bool {
    REUSE.with(|q| q.get())
}

/// Runs `f` with reuse switched on for this thread (see [`reuse_on`]).
pub fn with_reuse<T>(f: impl FnOnce() -> T) -> T {
    let before = REUSE.with(|q| q.replace(true));
    let out = f();
    REUSE.with(|q| q.set(before));
    out
}

/// `format!` for explanatory texts: empty while [`quiet()`]. Never for an error's text.
#[macro_export]
macro_rules! detail {
    ($($arg:tt)*) => {
        if $crate::quiet::quiet() { String::new() } else { format!($($arg)*) }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_switch_holds_inside_and_is_restored_after() {
        assert!(!quiet());
        let inner = with_quiet(|| (quiet(), crate::detail!("x = {}", 1), with_quiet(quiet)));
        assert_eq!(inner, (true, String::new(), true));
        assert!(!quiet());
        assert_eq!(crate::detail!("x = {}", 1), "x = 1");
    }

    #[test]
    fn the_reuse_switch_holds_inside_and_is_restored_after() {
        assert!(!reuse_on());
        assert_eq!(with_reuse(|| (reuse_on(), with_reuse(reuse_on), quiet())), (true, true, false));
        assert!(!reuse_on());
    }
}

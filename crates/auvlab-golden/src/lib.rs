//! The golden-file harness of auvlab's reproducibility tests (`docs/testing.md`).
//!
//! A golden file pins results to the bit: one line per value, `key bits decimal`, where
//! `bits` is the f64's bit pattern (or an integer) in hex and `decimal` a readable form that
//! is not compared. A header of `#` lines says what the file holds and how to regenerate it.
//! [`check_both_paths`] computes the values twice — with the run-time dispatch as the CPU
//! allows, and with the portable code forced through the caller's switch — and requires
//! both to give the file's bits; with `AUVLAB_BLESS=1` in the environment (what
//! `cargo xtask bless` sets) it rewrites the file from the dispatched pass first (the two
//! passes must still agree).
//!
//! ```
//! use auvlab_golden::{Line, differences, render};
//!
//! let now = vec![Line::float("run/cost", 0.1 + 0.2), Line::int("run/evaluations", 42)];
//! let file = render("an example", &now);
//! assert!(file.starts_with("# an example\n"));
//! assert!(differences(&file, &now).is_empty());
//! // A value that moves by one ulp is a difference.
//! let moved = vec![Line::float("run/cost", 0.3), Line::int("run/evaluations", 42)];
//! assert_eq!(differences(&file, &moved).len(), 1);
//! ```

use std::fmt::Write as _;
use std::path::Path;

/// One pinned value: a key, its exact bits and a readable decimal.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Line {
    /// What the value is (`controller/t5/eta[0]`, say); unique within a file.
    pub key: String,
    /// The f64's bit pattern, or the integer itself.
    pub bits: u64,
    /// The readable form written beside the bits (not compared).
    pub shown: String,
}

impl Line {
    /// An f64, pinned by its bits; shown in Rust's shortest round-trip form.
    pub fn float(key: impl Into<String>, v: f64) -> Self {
        Self {
            key: key.into(),
            bits: v.to_bits(),
            shown: format!("{v:?}"),
        }
    }

    /// An integer (a count, a hash).
    pub fn int(key: impl Into<String>, v: u64) -> Self {
        Self {
            key: key.into(),
            bits: v,
            shown: v.to_string(),
        }
    }
}

/// The FNV-1a (64-bit) offset basis: the hash of no values, where [`fnv1a`] starts.
pub const FNV1A_START: u64 = 0xcbf2_9ce4_8422_2325;

/// FNV-1a (64-bit) continued from `h` over the little-endian bytes of each value's bits, in
/// order: a pin for a long sequence (a convergence history, a whole trace).
///
/// ```
/// use auvlab_golden::{FNV1A_START, fnv1a};
/// let whole = fnv1a(FNV1A_START, [1.0, 2.0]);
/// assert_eq!(whole, fnv1a(fnv1a(FNV1A_START, [1.0]), [2.0]));
/// assert_ne!(whole, fnv1a(FNV1A_START, [2.0, 1.0]));
/// ```
pub fn fnv1a(mut h: u64, values: impl IntoIterator<Item = f64>) -> u64 {
    for v in values {
        for b in v.to_bits().to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

/// The file's text: `header` wrapped at 90 columns as `#` lines, then one line per value.
pub fn render(header: &str, lines: &[Line]) -> String {
    let mut s = String::new();
    let mut line = String::from("#");
    for w in header.split_whitespace() {
        if line.len() + 1 + w.len() > 90 {
            let _ = writeln!(s, "{line}");
            line = String::from("#");
        }
        line.push(' ');
        line.push_str(w);
    }
    let _ = writeln!(s, "{line}");
    for l in lines {
        let _ = writeln!(s, "{} {:016x} {}", l.key, l.bits, l.shown);
    }
    s
}

/// `(key, bits, decimal)` of every line that is not a comment or blank.
///
/// # Panics
/// On a line whose second field is not hexadecimal: the file is damaged, and the test that
/// reads it should fail saying which line.
pub fn parse(text: &str) -> Vec<(String, u64, String)> {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let mut it = l.splitn(3, ' ');
            let key = it.next().unwrap_or_default().to_string();
            let bits = u64::from_str_radix(it.next().unwrap_or_default(), 16)
                .unwrap_or_else(|e| panic!("golden line {l:?}: {e}"));
            (key, bits, it.next().unwrap_or_default().to_string())
        })
        .collect()
}

/// The differences between the golden file's text and `now`, one line each (empty:
/// identical keys and bits, in the same order).
pub fn differences(golden: &str, now: &[Line]) -> Vec<String> {
    let old = parse(golden);
    let mut d = Vec::new();
    if old.len() != now.len() {
        d.push(format!(
            "the file has {} values, this run {}",
            old.len(),
            now.len()
        ));
    }
    for ((key, bits, shown), l) in old.iter().zip(now) {
        if *key != l.key {
            d.push(format!("key {key:?} in the file, {:?} now", l.key));
        } else if *bits != l.bits {
            d.push(format!(
                "{key}: golden {shown} ({bits:016x}), now {} ({:016x})",
                l.shown, l.bits
            ));
        }
    }
    d
}

/// Calls the portable switch with `false` when dropped, also when a comparison panics.
struct PortableGuard(fn(bool));

impl Drop for PortableGuard {
    fn drop(&mut self) {
        (self.0)(false);
    }
}

/// Compares `compute()` with the golden file at `path` on the dispatched code path and on
/// the portable one (`force_portable(true)` for the second pass, `false` after it); with
/// `AUVLAB_BLESS=1` rewrites the file from the dispatched pass instead, and still requires the
/// two passes to agree with it.
///
/// # Panics
/// When a value moved on either path (the message lists up to 30 and says how to bless), or
/// the file cannot be read or written: this is a test's assertion.
pub fn check_both_paths(
    path: &Path,
    header: &str,
    compute: impl Fn() -> Vec<Line>,
    force_portable: fn(bool),
) {
    let dispatched = compute();
    let portable = {
        let _guard = PortableGuard(force_portable);
        force_portable(true);
        compute()
    };
    if std::env::var_os("AUVLAB_BLESS").is_some_and(|v| v == "1") {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir)
                .unwrap_or_else(|e| panic!("cannot create {}: {e}", dir.display()));
        }
        std::fs::write(path, render(header, &dispatched))
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
        eprintln!("blessed {}", path.display());
    }
    let golden = std::fs::read_to_string(path).unwrap_or_else(|e| {
        panic!(
            "cannot read {}: {e}; generate it with `cargo xtask bless`",
            path.display()
        )
    });
    for (label, lines) in [
        ("dispatched (AVX2 where available)", &dispatched),
        ("portable", &portable),
    ] {
        let d = differences(&golden, lines);
        assert!(
            d.is_empty(),
            "{} values of {} moved on the {label} code path:\n  {}\nIf the change is intended, \
             regenerate the golden files with `cargo xtask bless` in a commit of its own that \
             gives the before/after figures.",
            d.len(),
            path.display(),
            d.iter().take(30).cloned().collect::<Vec<_>>().join("\n  ")
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn render_then_parse_round_trips_every_value() {
        let lines = vec![
            Line::float("a", -0.0),
            Line::float("b", f64::MIN_POSITIVE),
            Line::float("c", 1e300),
            Line::int("d", u64::MAX),
        ];
        let header = "word ".repeat(40);
        let text = render(&header, &lines);
        assert!(text.lines().take_while(|l| l.starts_with('#')).count() > 1);
        assert!(text.lines().all(|l| l.len() <= 90 || !l.starts_with('#')));
        let back = parse(&text);
        assert_eq!(back.len(), lines.len());
        for ((k, b, _), l) in back.iter().zip(&lines) {
            assert_eq!((k, *b), (&l.key, l.bits));
        }
        assert!(differences(&text, &lines).is_empty());
    }

    #[test]
    fn differences_name_the_moved_value_a_renamed_key_and_a_count_change() {
        let before = vec![Line::float("x", 1.0), Line::float("y", 2.0)];
        let text = render("h", &before);
        let d = differences(&text, &[Line::float("x", 1.0), Line::float("y", 2.5)]);
        assert_eq!(d.len(), 1);
        assert!(d[0].starts_with("y: golden 2.0"), "{d:?}");
        let d = differences(&text, &[Line::float("x", 1.0), Line::float("z", 2.0)]);
        assert!(d[0].contains("\"z\""), "{d:?}");
        let d = differences(&text, &before[..1]);
        assert!(d[0].contains("2 values, this run 1"), "{d:?}");
    }

    #[test]
    fn both_paths_must_match_and_the_switch_is_released() {
        use std::sync::atomic::{AtomicBool, Ordering};
        static PORTABLE: AtomicBool = AtomicBool::new(false);
        fn set(on: bool) {
            PORTABLE.store(on, Ordering::SeqCst);
        }
        let dir = std::env::temp_dir().join(format!("auvlab-golden-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("g.txt");
        let same = || vec![Line::float("v", 1.5)];
        std::fs::write(&path, render("h", &same())).unwrap();
        check_both_paths(&path, "h", same, set);
        assert!(!PORTABLE.load(Ordering::SeqCst));
        // A result that differs on the portable pass fails, and the switch is still released.
        let differs = || {
            vec![Line::float(
                "v",
                if PORTABLE.load(Ordering::SeqCst) {
                    2.0
                } else {
                    1.5
                },
            )]
        };
        let r = std::panic::catch_unwind(|| check_both_paths(&path, "h", differs, set));
        assert!(r.is_err());
        assert!(!PORTABLE.load(Ordering::SeqCst));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

//! Replays fuzz corpora through the targets' checks without libFuzzer (stable toolchain):
//! `replay DIR...`, each DIR named after its target (`corpus/scenario`, …) or holding one
//! sub-folder per target. Prints how many inputs each target ran; a panic is a failure.

use std::path::Path;

fn target_of(dir: &Path) -> Option<fn(&[u8])> {
    match dir.file_name()?.to_str()? {
        "scenario" => Some(auvlab_fuzz::scenario),
        "vehicle" => Some(auvlab_fuzz::vehicle),
        "params" => Some(auvlab_fuzz::params),
        _ => None,
    }
}

fn replay(dir: &Path) -> usize {
    let Some(f) = target_of(dir) else {
        let mut n = 0;
        if let Ok(entries) = std::fs::read_dir(dir) {
            for e in entries.flatten() {
                if e.path().is_dir() {
                    n += replay(&e.path());
                }
            }
        }
        return n;
    };
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .map(|r| {
            r.flatten()
                .map(|e| e.path())
                .filter(|p| p.is_file())
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    for p in &files {
        f(&std::fs::read(p).expect("a readable corpus file"));
    }
    println!(
        "{}: {} inputs replayed, no panic",
        dir.display(),
        files.len()
    );
    files.len()
}

fn main() {
    let total: usize = std::env::args()
        .skip(1)
        .map(|d| replay(Path::new(&d)))
        .sum();
    println!("{total} inputs replayed");
}

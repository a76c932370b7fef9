// Bake two identities of the build into the binary:
// - SPH_GIT_REVISION, the git revision, with "-dirty" when the solver's
//   sources (the paths below) differ from it (run.json and the Parquet metadata: a run of an
//   uncommitted build must not pass for one of the commit);
// - SPH_SOLVER_SOURCE, a digest of the files that decide what a run
//   computes (the solver's and the runner's sources, their manifests, the
//   lock file, the build flags), so that a resumed run tells a build of
//   other solver sources from a later commit that changed only documents,
//   reports or tools.
use std::path::{Path, PathBuf};

/// What a run's numbers depend on, relative to the workspace root. The
/// other binaries of sph-run (`src/bin`: bench, validate, stability) do not
/// run a case's steps differently and are left out.
const SOLVER_DIRS: [&str; 2] = ["crates/sph-core/src", "crates/sph-run/src"];
const SOLVER_FILES: [&str; 5] = [
    "crates/sph-core/Cargo.toml",
    "crates/sph-run/Cargo.toml",
    "Cargo.toml",
    "Cargo.lock",
    ".cargo/config.toml",
];
const SKIPPED_DIR: &str = "crates/sph-run/src/bin";

fn main() {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let rev = git(&["rev-parse", "--short=12", "HEAD"]).unwrap_or_else(|| "unknown".to_string());
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let files = solver_files(&root);
    // The same files for the "-dirty" check, the digest and the rerun
    // triggers: an edit elsewhere (jump-chart, a test, src/bin) neither
    // marks the revision dirty nor rebuilds, and in release relinks, sph-run.
    // A new solver file needs a `mod` line in one already listed.
    let paths: Vec<String> = files.iter().map(|f| format!("../../{}", slash(f))).collect();
    let mut status = vec!["status", "--porcelain", "--untracked-files=no", "--"];
    status.extend(paths.iter().map(String::as_str));
    let dirty = git(&status).is_some_and(|s| !s.is_empty());
    let suffix = if dirty { "-dirty" } else { "" };
    println!("cargo:rustc-env=SPH_GIT_REVISION={rev}{suffix}");
    println!(
        "cargo:rustc-env=SPH_SOLVER_SOURCE={:016x}",
        solver_digest(&root, &files)
    );

    println!("cargo:rerun-if-changed=../../.git/HEAD");
    println!("cargo:rerun-if-changed=../../.git/refs/heads");
    for p in &paths {
        println!("cargo:rerun-if-changed={p}");
    }
}

/// The solver's files, relative to `root`, sorted.
fn solver_files(root: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = SOLVER_FILES.iter().map(PathBuf::from).collect();
    for dir in SOLVER_DIRS {
        collect(root, Path::new(dir), &mut files);
    }
    files.sort();
    files
}

fn slash(f: &Path) -> String {
    f.to_string_lossy().replace('\\', "/")
}

/// FNV-1a 64 over each file's path (relative to `root`, '/'-separated) and
/// bytes, in path order; a missing file counts as empty.
fn solver_digest(root: &Path, files: &[PathBuf]) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut eat = |bytes: &[u8]| {
        for &b in bytes {
            h = (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    for f in files {
        eat(slash(f).as_bytes());
        eat(&[0]);
        eat(&std::fs::read(root.join(f)).unwrap_or_default());
        eat(&[0]);
    }
    h
}

/// The files under `root/dir`, recursively, as paths relative to `root`.
fn collect(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) {
    if dir == Path::new(SKIPPED_DIR) {
        return;
    }
    let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
        return;
    };
    for e in entries.flatten() {
        let rel = dir.join(e.file_name());
        match e.file_type() {
            Ok(t) if t.is_dir() => collect(root, &rel, out),
            Ok(t) if t.is_file() => out.push(rel),
            _ => {}
        }
    }
}
